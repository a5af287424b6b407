"""The ``kinematic`` and ``dynamic`` levels of the validation ladder.

Both plan every skill in order against the predicted belief (:meth:`Cell.predict`), with no
backend. ``kinematic``: every IK target of every step is reachable within the joint limits
and every stiff motion clears the cell, the other arm and the arm itself (failures name the
step, the arm and the residual or the contact); the two branches of a ``parallel`` block are
checked against each other in time (K003, :mod:`.parallel_arms`). ``dynamic``: every planned trajectory stays
within the position, velocity, acceleration, jerk and peak-torque limits with the payload each
arm carries (RNEA), and (D002) the RMS torque over any 15 s of the dish within each actuator's
continuous rating (the 15 s stall torque) -- a sustained load, not a peak -- every violation
named by step, arm, joint and time. Both exit 3 (infeasible).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from yori.engine.cell import SkippedStep
from yori.engine.validation.checks import CheckContext, register_level
from yori.engine.validation.limit_hints import slower
from yori.exceptions import EXIT_INFEASIBLE, EXIT_RUNTIME, InternalError
from yori.schemas.diagnostics import Diagnostic, Severity

FloatArray = np.ndarray

if TYPE_CHECKING:
    from yori.engine.compiler.plan import Plan
    from yori.planning.limits import JointLimits
    from yori.planning.trajectory import Trajectory
    from yori.robot.model import RobotModel

__all__ = ["dynamic", "kinematic"]


class _Predictions:
    """Each recipe's cell and predicted steps, planned once per file version (the kinematic and
    the dynamic level, and a later validation of the same file, share them); the 8 latest."""

    def __init__(self, size: int = 8) -> None:
        self.size = size
        self._cache: dict[tuple[str, float], tuple[Any, tuple[Any, ...]]] = {}

    def __call__(
        self,
        path: str,
        mtime: float,
        plan: Plan | None = None,
        on_step: Callable[[int, int, str], None] | None = None,
    ) -> tuple:  # type: ignore[type-arg]
        """``(cell, steps)`` of ``path``; ``plan``: the recipe as the ladder compiled it
        (default: compile it again); ``on_step``: :meth:`Cell.predict`'s progress callback."""
        key = (path, mtime)
        if key not in self._cache:
            from yori.engine.cell import Cell

            cell = Cell.from_recipe(path) if plan is None else Cell.from_plan(plan, path)
            if len(self._cache) >= self.size:
                self._cache.pop(next(iter(self._cache)))
            steps = cell.predict() if on_step is None else cell.predict(on_step)
            self._cache[key] = (cell, tuple(steps))
        return self._cache[key]

    def cache_clear(self) -> None:
        self._cache.clear()


_predicted = _Predictions()


def _steps(ctx: CheckContext) -> tuple:  # type: ignore[type-arg]
    if ctx.plan.kind != "recipe":
        return None, ()
    p = Path(ctx.path)
    return _predicted(str(p), p.stat().st_mtime, ctx.plan, _progress(ctx.path, "kinematic"))


def _progress(path: str, level: str) -> Callable[[int, int, str], None] | None:
    from yori.engine.validation import progress

    if not progress.listening():
        return None

    def on_step(index: int, count: int, label: str) -> None:
        progress.report(progress.Stage(path, "step", level, label, index / max(count, 1)))

    return on_step


def kinematic(ctx: CheckContext) -> Iterable[Diagnostic]:
    cell, steps = _steps(ctx)
    yield from _step_errors(steps)
    if cell is not None:
        from yori.engine.validation.parallel_arms import parallel_crossings

        yield from parallel_crossings(cell, steps)


def _step_errors(steps: tuple) -> Iterable[Diagnostic]:  # type: ignore[type-arg]
    """K001 (infeasible), K002 (skipped after a failure) or X001 (a bug) of each step."""
    for step in steps:
        if step.error is None:
            continue
        who = f"step {step.call.label!r} ({step.call.skill}, arm {'/'.join(step.call.arms) or '-'})"
        if isinstance(step.error, InternalError):
            code, severity, exit_code = "X001", Severity.ERROR, EXIT_RUNTIME
        elif isinstance(step.error, SkippedStep):
            code, severity, exit_code = "K002", Severity.NOTE, EXIT_INFEASIBLE
        else:
            code, severity, exit_code = "K001", Severity.ERROR, EXIT_INFEASIBLE
        yield Diagnostic(
            code,
            f"{who}: {step.error}",
            step.call.pos,
            severity=severity,
            via=step.call.via,
            exit_code=exit_code,
        )


def _joint_violations(
    traj: Trajectory, limits: JointLimits, tau: FloatArray
) -> Iterator[tuple[str, str, float, float, float]]:
    """(kind, joint, time, value, limit) of every joint over a limit, worst sample per joint
    (``tau``: the trajectory's RNEA torques with its payload)."""
    lim = limits.subset(traj.joint_names)
    # a hold's knots are all its first (bit for bit): the worst sample is the first one
    n = 1 if traj.is_hold and np.array_equal(tau[-1], tau[0]) else len(traj.times)
    times = traj.times[:n]
    values = {
        "velocity": (traj.dq[:n], lim.velocity, "rad/s"),
        "acceleration": (traj.ddq[:n], lim.acceleration, "rad/s^2"),
        "jerk": (traj.jerk[:n], lim.jerk, "rad/s^3"),
        "torque": (tau[:n], lim.torque, "N m"),
    }

    for j, name in enumerate(traj.joint_names):
        q = traj.q[:n, j]
        below, above = lim.lower[j] - q, q - lim.upper[j]
        worst = int(np.argmax(np.maximum(below, above)))
        if max(below[worst], above[worst]) > 1e-6:
            bound = lim.lower[j] if below[worst] > 0 else lim.upper[j]
            yield "position", name, float(times[worst]), float(q[worst]), float(bound)
        for kind, (val, bound_arr, _unit) in values.items():
            k = int(np.argmax(np.abs(val[:, j])))
            if abs(val[k, j]) > bound_arr[j] * (1 + 1e-6):
                yield kind, name, float(times[k]), float(val[k, j]), float(bound_arr[j])


THERMAL_WINDOW = 15.0
"""The BEAR continuous rating is a 15 s stall torque (seed Fig. 2.9): the RMS torque over any
15 s of the dish must stay within it."""


@dataclass
class _Timeline:
    """Piecewise-constant torque samples of the whole dish (t0, duration, tau, step)."""

    t: list[float]
    dt: list[float]
    tau: list[FloatArray]
    step: list[int]

    def add(self, t0: float, traj: Trajectory, tau: FloatArray, step: int) -> None:
        """``traj`` from ``t0`` s of the dish with its RNEA torques ``tau``."""
        held_still = not np.any(traj.dq) and not np.any(traj.ddq)
        if held_still:  # a hold: one static torque for the whole duration
            tau = tau[:1]
            times, widths = np.array([0.0]), np.array([traj.duration])
        else:
            times = traj.times - traj.times[0]
            widths = np.diff(np.append(times, times[-1]))
        for ti, wi, taui in zip(times, widths, tau, strict=True):
            if wi > 0:
                self.t.append(t0 + float(ti))
                self.dt.append(float(wi))
                self.tau.append(taui)
                self.step.append(step)

    def worst_windows(self, window: float) -> tuple[FloatArray, FloatArray, list[int], float]:
        """Per joint: the largest RMS torque over any ``window`` s (or the whole dish when it is
        shorter), where that window starts, the step loading the joint most in it, and the
        window length used."""
        t, dt = np.array(self.t), np.array(self.dt)
        tau2 = np.array(self.tau) ** 2
        energy = np.vstack([np.zeros(tau2.shape[1]), np.cumsum(tau2 * dt[:, None], axis=0)])
        edges = np.append(t, t[-1] + dt[-1])
        w = min(window, float(edges[-1] - edges[0]))
        ends = np.searchsorted(edges, edges[:-1] + w, side="right") - 1
        ends = np.clip(ends, 0, len(edges) - 1)
        span = np.maximum(edges[ends] - edges[:-1], 1e-9)
        rms = np.sqrt((energy[ends] - energy[:-1]) / np.maximum(span, w)[:, None])
        best = np.argmax(rms, axis=0)
        steps = []
        for j, i in enumerate(best):
            load = tau2[i : max(ends[i], i + 1), j] * dt[i : max(ends[i], i + 1)]
            steps.append(self.step[i + int(np.argmax(load))])
        return rms[best, np.arange(rms.shape[1])], edges[best], steps, w


class _Torques:
    """RNEA torques of each planned trajectory with its payloads, plus what a press adds to
    both arms (:mod:`~yori.engine.validation.press_torques`), computed once for both the limit
    check and the sustained-load timeline (one loaded model per payload combination)."""

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        self._models: dict[tuple[tuple[str, Any], ...], RobotModel] = {}
        self._tau: dict[tuple[int, bool], tuple[Trajectory, FloatArray]] = {}

    def model(self, payloads: Any) -> RobotModel:
        """The robot carrying a segment's loads as the executor models them (full mass
        properties where the segment has them, see :class:`yori.world.loads.Loads`)."""
        from yori.world.loads import loaded_model, loads_of

        loads = loads_of(payloads)
        key = tuple(sorted(loads.items()))
        if key not in self._models:
            self._models[key] = loaded_model(self.robot, dict(key))
        return self._models[key]

    def of(self, seg: Any, press: bool = True) -> FloatArray:
        """Torques along ``seg.trajectory`` (keyed by the segment object, kept alive here),
        with what a press adds (``press``) or the motion's alone."""
        hit = self._tau.get((id(seg), press))
        if hit is None:
            from yori.engine.validation.press_torques import press_torques

            model, traj = self.model(seg.payloads), seg.trajectory
            tau = self.of(seg, press=False) if press else traj.torques(model)
            pressed = None
            if press:
                pressed = press_torques(model, traj.full_q(model)[0], traj.joint_names, seg.modes)
            hit = (seg, tau if pressed is None else tau + pressed)
            self._tau[(id(seg), press)] = hit
        return hit[1]


def _worst_sustained(
    steps: tuple,
    torques: _Torques,
    press: bool,  # type: ignore[type-arg]
) -> tuple[FloatArray, FloatArray, list[int], float] | None:
    """:meth:`_Timeline.worst_windows` of the whole predicted dish (None: nothing planned)."""
    line = _Timeline([], [], [], [])
    t0 = 0.0
    for index, step in enumerate(steps):
        if step.plan is None:
            continue
        for seg in step.plan.segments:
            if seg.trajectory is not None:
                line.add(t0, seg.trajectory, torques.of(seg, press), index)
            t0 += seg.duration
    return line.worst_windows(THERMAL_WINDOW) if line.t else None


def _thermal(cell: Any, steps: tuple, torques: _Torques) -> Iterator[Diagnostic]:  # type: ignore[type-arg]
    """Sustained load over the whole predicted dish against the continuous ratings: D002 (an
    error) on the motion's torques; D004 (a warning) where only a press's share takes a joint
    over its rating (docs/limitations.md item 18)."""
    motion = _worst_sustained(steps, torques, press=False)
    if motion is None:
        return
    presses = any(
        float(getattr(m, "press_force", 0.0)) > 0.0
        for step in steps
        if step.plan is not None
        for seg in step.plan.segments
        for m in seg.modes.values()
    )  # the second timeline only where a press adds to the torques
    pressed = (_worst_sustained(steps, torques, press=True) if presses else None) or motion
    desc = cell.robot.description
    for j, joint in enumerate(desc.joint_names):
        rating = desc.joints[j].continuous_torque
        for code, (rms, start, where, window) in (("D002", motion), ("D004", pressed)):
            if rms[j] <= rating * (1 + 1e-6):
                continue
            call = steps[where[j]].call
            text = (
                f"step {call.label!r} ({call.skill}, arm {'/'.join(call.arms) or '-'}): sustained "
                f"torque of {joint} is {rms[j]:.3g} N m RMS over {window:.3g} s from "
                f"t={start[j]:.1f} s of the dish, over its continuous rating {rating:g} N m "
                f"({desc.joints[j].actuator.model})"
            )
            if code == "D004":
                text += f" with the press of a pressing step (the motion alone: {motion[0][j]:.3g})"
            yield Diagnostic(
                code,
                text,
                call.pos,
                severity=Severity.ERROR if code == "D002" else Severity.WARNING,
                via=call.via,
                exit_code=EXIT_INFEASIBLE,
            )
            break


def dynamic(ctx: CheckContext) -> Iterable[Diagnostic]:
    cell, steps = _steps(ctx)
    if cell is None:
        return
    torques = _Torques(cell.robot)
    for step in steps:
        if step.plan is None:
            continue
        for seg in step.plan.segments:
            if seg.trajectory is None:
                continue
            carried = ", ".join(
                f"{m:g} kg in the {a} arm" for a, m in seg.payloads.items() if m > 0
            )
            for kind, joint, t, value, limit in _joint_violations(
                seg.trajectory, cell.limits, torques.of(seg)
            ):
                yield Diagnostic(
                    "D001",
                    f"step {step.call.label!r} ({step.call.skill}, arm {'/'.join(step.call.arms) or '-'}), segment "
                    f"{seg.label!r}: {kind} of {joint} reaches {value:+.4g} at t={t:.2f} s, limit "
                    f"{limit:.4g} (over by {abs(value) - abs(limit):.3g})"
                    + (f" with {carried}" if carried else "")
                    + slower(step.call, seg.label, kind, value, limit),
                    step.call.pos,
                    via=step.call.via,
                    exit_code=EXIT_INFEASIBLE,
                )
            yield from _guard_trips(step, seg, torques)
    yield from _thermal(cell, steps, torques)


def _guard_trips(step: Any, seg: Any, torques: _Torques) -> Iterator[Diagnostic]:
    """D003: the guard's torque check, predicted with the executor's profile (planned torque
    plus the stiff loop's feedback at the allowed tracking error), where D001 has not fired."""
    from yori.control.guard_prediction import guard_torque_trips
    from yori.control.profile import ControlProfile

    traj, tau = seg.trajectory, torques.of(seg)
    profile = ControlProfile.for_robot(torques.robot.description)
    model = torques.model(seg.payloads)
    for trip in guard_torque_trips(model, traj.q, tau, profile, traj.joint_names):
        if abs(trip.planned) > trip.limit:
            continue  # D001 names it
        yield Diagnostic(
            "D003",
            f"step {step.call.label!r} ({step.call.skill}, arm {'/'.join(step.call.arms) or '-'}), "
            f"segment {seg.label!r}: the guard will trip on torque of {trip.joint}: planned "
            f"{trip.planned:+.4g} N m at t={float(traj.times[trip.index]):.2f} s plus "
            f"{trip.allowance:.3g} N m of tracking feedback exceeds its limit {trip.limit:.4g}",
            step.call.pos,
            via=step.call.via,
            exit_code=EXIT_INFEASIBLE,
        )


register_level("kinematic", kinematic, replace=True)
register_level("dynamic", dynamic, replace=True)
