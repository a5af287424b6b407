"""Seed 2.4.2 reproduced: five trajectories through three Cartesian key points (left arm).

Usage:
    python benchmarks/trajectory_comparison.py [--figures docs/figures/planning] [--no-figures]

Prints duration, peak |torque| per joint, integral of squared jerk, max |jerk| and solve time
for: the SE(3) reference spline path (minimum-jerk time scaling), TOPP-RA on it, the jerk/time
NLP warm-started from TOPP-RA, minimum jerk stopping at the via point and optimised minimum
jerk through it. Limits: description velocity limits, default acceleration limits, continuous
torque ratings (33 / 4.2 N m), 2 kg payload. Figures like Figs. 2.36-2.44.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from yori.planning.jerk_time_nlp import optimize_jerk_time
from yori.planning.limits import JointLimits, LimitKind
from yori.planning.metrics import TrajectoryMetrics, measure
from yori.planning.min_jerk import min_jerk_stop_at_vias, min_jerk_through_vias
from yori.planning.scenario import SeedScenario
from yori.planning.timing import fit_duration
from yori.planning.toppra_param import toppra_parameterize
from yori.planning.trajectory import Trajectory
from yori.robot.model import RobotModel

KINDS = (LimitKind.POSITION, LimitKind.VELOCITY, LimitKind.ACCELERATION, LimitKind.TORQUE)


def _timed(fn: Callable[[], Trajectory]) -> tuple[Trajectory, float]:
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def run() -> tuple[list[Trajectory], list[float], RobotModel, JointLimits, SeedScenario]:
    sc = SeedScenario()
    model = RobotModel.load(payloads={sc.arm: sc.payload_kg})
    lim = JointLimits.from_description(sc.joint_names, torque="continuous")
    path = sc.reference_path()
    keys = sc.key_configurations()
    trajs, times = [], []

    ref, t = _timed(
        lambda: fit_duration(
            lambda T: path.as_trajectory(T, profile="min_jerk", label="reference spline path"),
            lim,
            model,
            kinds=KINDS[1:],
        )
    )
    trajs.append(ref)
    times.append(t)
    tp, t = _timed(lambda: toppra_parameterize(path, lim, model))
    trajs.append(tp)
    times.append(t)
    fv = tp.times[int(np.argmin(np.linalg.norm(tp.q - keys[1], axis=1)))] / tp.duration
    nlp, t = _timed(lambda: optimize_jerk_time(tp, lim, model, vias=[(fv, keys[1])]).trajectory)
    trajs.append(nlp)
    times.append(t)
    stop, t = _timed(
        lambda: min_jerk_stop_at_vias(
            keys, sc.joint_names, limits=lim, model=model, held_q=sc.held_q
        )
    )
    trajs.append(stop)
    times.append(t)
    thru, t = _timed(
        lambda: min_jerk_through_vias(
            keys, sc.joint_names, limits=lim, model=model, held_q=sc.held_q
        )
    )
    trajs.append(thru)
    times.append(t)
    return trajs, times, model, lim, sc


def table(metrics: list[TrajectoryMetrics], times: list[float], names: tuple[str, ...]) -> str:
    short = [n.replace("left_", "").replace("shoulder_", "sh_") for n in names]
    head = f"{'trajectory':28s} {'T [s]':>6s} " + " ".join(f"{s:>9s}" for s in short)
    head += f" {'∫jerk² ':>10s} {'max|jerk|':>10s} {'solve [s]':>9s}"
    lines = [head, "-" * len(head)]
    for m, t in zip(metrics, times, strict=True):
        tau = " ".join(f"{x:9.2f}" for x in m.peak_torque)
        lines.append(
            f"{m.label:28s} {m.duration:6.3f} {tau} {m.jerk_integral:10.3g} {m.max_jerk:10.3g}"
            f" {t:9.3f}"
        )
    return "\n".join(lines)


def figures(
    trajs: list[Trajectory], metrics: list[TrajectoryMetrics], model: RobotModel, out: Path
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    slugs = ("reference", "toppra", "nlp", "minjerk_stop", "minjerk_through")
    for slug, tr in zip(slugs, trajs, strict=True):
        tr.plot(out / f"traj_{slug}.png", model, dpi=55)
    names = trajs[0].joint_names
    for kind in ("torque", "jerk"):
        fig, axes = plt.subplots(len(names), 1, figsize=(7, 1.4 * len(names)), sharex=True)
        for tr in trajs:
            dt = 0.005
            t = np.linspace(0, tr.duration, int(np.ceil(tr.duration / dt)) + 1)
            q, dq, ddq = tr.sample(t)
            if kind == "jerk":
                y = np.gradient(ddq, t, axis=0)
            else:
                y = Trajectory(t, q, dq, ddq, 0 * q, names, tr.held_q).torques(model)
            for j, ax in enumerate(axes):
                ax.plot(t, y[:, j], lw=1, label=tr.label)
                ax.set_ylabel(names[j].replace("left_", ""), fontsize=7)
        axes[0].legend(fontsize=6, ncol=2)
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(f"{kind} profiles (cf. seed Fig. {'2.41' if kind == 'torque' else '2.42'})")
        fig.tight_layout()
        fig.savefig(out / f"{kind}_profiles.png", dpi=70)
        plt.close(fig)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.2))
    w = 0.8 / len(metrics)
    x = np.arange(len(names))
    for k, m in enumerate(metrics):
        a1.bar(x + k * w, m.peak_torque, w, label=m.label)
    a1.set_xticks(x + 0.4 - w / 2, [n.replace("left_", "") for n in names], fontsize=6, rotation=30)
    a1.set_ylabel("peak |torque| [N m]")
    a1.legend(fontsize=6)
    a2.bar(
        range(len(metrics)),
        [m.jerk_integral for m in metrics],
        color=[f"C{k}" for k in range(len(metrics))],
    )
    a2.set_yscale("log")
    a2.set_xticks(
        range(len(metrics)), [m.label.split(" (")[0] for m in metrics], fontsize=6, rotation=30
    )
    a2.set_ylabel("∫|jerk|² dt [rad²/s⁵]")
    fig.suptitle("peak torque and integrated squared jerk (cf. seed Figs. 2.43/2.44)")
    fig.tight_layout()
    fig.savefig(out / "bars.png", dpi=70)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--figures", type=Path, default=Path("docs/figures/planning"))
    ap.add_argument("--no-figures", action="store_true")
    args = ap.parse_args()
    trajs, times, model, lim, _ = run()
    metrics = [measure(tr, model) for tr in trajs]
    print(table(metrics, times, trajs[0].joint_names))
    for tr in trajs:
        rep = tr.check_limits(lim, model, kinds=KINDS)
        print(f"{tr.label:28s} limits {'ok' if rep.ok else 'VIOLATED'}; tightest: {rep.worst}")
    if not args.no_figures:
        figures(trajs, metrics, model, args.figures)
        print(f"figures in {args.figures}")


if __name__ == "__main__":
    main()
