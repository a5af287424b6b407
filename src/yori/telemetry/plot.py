"""PNG plots of a run log: joint positions and torques, one figure per step plus the whole run.

Vertical lines mark step starts (grey, whole run), faults (red dashed), safe stops (red dotted)
and retries (orange dotted).

matplotlib (extra ``plot``) is imported lazily with the non-interactive Agg backend, so this works
on a headless machine. Given a robot description, torque panels draw the actuators' peak torque
as dashed lines (where that does not flatten the data: within 1.25 times the largest torque).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np

from yori._optional import require
from yori.robot.description import RobotDescription
from yori.telemetry.records import JointSeries, LogData

__all__ = ["plot_log"]


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", text).strip("_") or "step"


def plot_log(
    log: LogData,
    out_dir: str | Path,
    *,
    description: RobotDescription | None = None,
    dpi: int = 100,
) -> list[Path]:
    """Write ``run.png`` and ``NN_<step>.png`` per step into ``out_dir``; return the paths."""
    require("matplotlib")
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
    js = log.joints
    peak = _peaks(js, description)
    marks = _marks(log)
    title = f"{log.path.name}: whole run ({log.status})"
    whole = _figure(plt, js, title, peak, [(s.start, "0.8", "-") for s in log.steps] + marks)
    written.append(_save(plt, whole, out / "run.png", dpi))
    for i, step in enumerate(log.steps, start=1):
        end = step.end if step.end is not None else (log.t_range[1] if log.t_range else step.start)
        window = js.window(step.start, end)
        title = f"step {step.step_id}" + (f" ({step.name})" if step.name else "")
        title += f": {step.outcome.value}, {end - step.start:.3f} s"
        if step.arms:
            title += f", arms {', '.join(step.arms)}"
        inside = [m for m in marks if step.start <= m[0] <= end]
        fig = _figure(plt, window, title, peak, inside)
        written.append(_save(plt, fig, out / f"{i:02d}_{_slug(step.step_id)}.png", dpi))
    return written


_MARKS = {"fault": ("tab:red", "--"), "safe_stop": ("tab:red", ":"), "retry": ("tab:orange", ":")}


def _marks(log: LogData) -> list[tuple[float, str, str]]:
    """Vertical lines (t, color, style) for faults, safe stops and retries."""
    return [(e.t, *_MARKS[e.kind.value]) for e in log.events if e.kind.value in _MARKS]


def _peaks(js: JointSeries, description: RobotDescription | None) -> np.ndarray | None:
    if description is None:
        return None
    try:
        return np.array([description.joint(n).effort_limit for n in js.names])
    except KeyError:
        return None


def _figure(
    plt: Any,
    js: JointSeries,
    title: str,
    peak: np.ndarray | None,
    marks: list[tuple[float, str, str]],
) -> Any:
    fig, (ax_q, ax_tau) = plt.subplots(2, 1, sharex=True, figsize=(10, 7), layout="constrained")
    fig.suptitle(title)
    colors = plt.get_cmap("tab20")
    for j, name in enumerate(js.names):
        c = colors(j % 20)
        ax_q.plot(js.t, js.q[:, j], color=c, lw=1.0, label=name)
        ax_tau.plot(js.t, js.tau[:, j], color=c, lw=1.0)
    if peak is not None and len(js):
        top = float(np.nanmax(np.abs(js.tau))) if np.isfinite(js.tau).any() else 0.0
        # a dashed pair per distinct actuator rating, only where it would not flatten the data
        for p in sorted(set(peak.tolist())):
            if p <= 1.25 * top:
                for sign in (1.0, -1.0):
                    ax_tau.axhline(sign * p, color="0.5", ls="--", lw=0.8)
    for t, color, style in marks:  # step starts (grey), faults and stops (red), retries
        ax_q.axvline(t, color=color, ls=style, lw=0.8)
        ax_tau.axvline(t, color=color, ls=style, lw=0.8)
    if not len(js):
        ax_q.text(0.5, 0.5, "no joint states in this span", ha="center", transform=ax_q.transAxes)
    ax_q.set_ylabel("position [rad]")
    ax_tau.set_ylabel("torque [N m]")
    ax_tau.set_xlabel("t [s]")
    if js.names:
        ax_q.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
    for ax in (ax_q, ax_tau):
        ax.grid(True, lw=0.3)
    return fig


def _save(plt: Any, fig: Any, path: Path, dpi: int) -> Path:
    try:
        fig.savefig(path, dpi=dpi, metadata={"Software": None})
    finally:
        plt.close(fig)
    return path
