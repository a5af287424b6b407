"""Per-tick compute time of each controller (11 joints) and MPC solve time per horizon.

Usage::

    python benchmarks/control_timing.py [--ticks 2000]

Prints median and p99 in microseconds (MPC: median, p95, p99 in ms per solve). States come from a recorded inverse-dynamics run of the
tracking sequence, so every controller sees realistic, changing inputs.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from yori.control import (
    ArmImpedance,
    ImpedanceController,
    InverseDynamicsController,
    JerkMPCController,
    PDController,
    SafetyGuard,
    TaskSpaceInverseDynamicsController,
    full_sampler,
)
from yori.control.experiments import TRACKING_SEQUENCE, sequence_trajectory
from yori.hardware.backend import JointState
from yori.robot.model import RobotModel


def _stats(samples: list[float]) -> tuple[float, float]:
    us = np.array(samples) * 1e6
    return float(np.median(us)), float(np.percentile(us, 99))


def _time(fn: Callable[[int], object], n: int) -> tuple[float, float]:
    out = []
    for i in range(n):
        t0 = time.perf_counter()
        fn(i)
        out.append(time.perf_counter() - t0)
    return _stats(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--ticks", type=int, default=2000)
    ap.add_argument("--solves", type=int, default=200)
    args = ap.parse_args()
    model = RobotModel.load(payloads={"left": 2.0}, armature=True)
    traj = sequence_trajectory(TRACKING_SEQUENCE, 3.0)
    sample = full_sampler(traj, model.joint_names)
    rng = np.random.default_rng(0)
    refs = [sample(k * 0.001) for k in range(args.ticks)]
    states = [
        JointState(
            t=r.t,
            q=r.q + rng.normal(0, 1e-3, 11),
            dq=r.dq + rng.normal(0, 1e-2, 11),
            tau=np.zeros(11),
        )
        for r in refs
    ]
    imp = ImpedanceController(
        model,
        {"left": ArmImpedance.compliant(), "right": ArmImpedance.stiff()},
        sync_stiffness=200.0,
    )
    unbounded = ImpedanceController(  # the textbook law: no per-mode damping bound
        model,
        {"left": ArmImpedance.compliant(), "right": ArmImpedance.stiff()},
        sync_stiffness=200.0,
        dt=None,
    )
    idc = InverseDynamicsController(model)
    guard = SafetyGuard.for_robot(tracking_error=10.0)
    rows: list[tuple[str, float, float]] = []
    ctrls = {
        "pd": PDController(RobotModel.load(armature=True)),
        "inverse_dynamics": idc,
        "task_inverse_dynamics": TaskSpaceInverseDynamicsController(model),
        "impedance (2 arms + sync)": imp,
        "impedance, damping unbounded (dt=None)": unbounded,
    }
    for name, ctrl in ctrls.items():
        rows.append((name, *_time(lambda i, c=ctrl: c.compute(states[i], refs[i]), args.ticks)))
    cmds = [idc.compute(states[i], refs[i]) for i in range(args.ticks)]
    rows.append(
        ("safety guard", *_time(lambda i: guard.check(states[i], cmds[i], refs[i], []), args.ticks))
    )

    def combined(i: int) -> None:
        idc.compute(states[i], refs[i])
        command = imp.compute(states[i], refs[i])
        guard.check(states[i], command, refs[i], [])

    rows.append(("inverse dynamics + impedance + guard", *_time(combined, args.ticks)))
    print(f"per-tick compute, 11 joints, {args.ticks} ticks (us)")
    print(f"{'controller':40s} {'median':>9s} {'p99':>9s}")
    for name, med, p99 in rows:
        print(f"{name:40s} {med:9.1f} {p99:9.1f}")

    print(
        f"\nMPC solve (linearise + QP), {args.solves} closed-loop solves 10 ms apart (ms);"
        " 'condensed': the controller's path, 'bounded QP': OSQP forced"
    )
    print(f"{'horizon':>8s} {'path':>11s} {'median':>9s} {'p95':>9s} {'p99':>9s} {'vars':>6s}")
    for horizon, condensed in ((10, True), (20, True), (50, True), (20, False)):
        mpc = JerkMPCController(model, traj, horizon=horizon, step=0.01)
        mpc.solve(0.0, refs[0].q, refs[0].dq, condensed=condensed)  # setup
        mpc.solve_times.clear()
        for k in range(args.solves):
            i = (10 * k) % len(refs)
            mpc.solve(refs[i].t, states[i].q, states[i].dq, condensed=condensed)
        ms = np.array(mpc.solve_times) * 1e3
        med, p95, p99 = (float(np.percentile(ms, p)) for p in (50, 95, 99))
        path = "condensed" if condensed else "bounded QP"
        print(f"{horizon:8d} {path:>11s} {med:9.2f} {p95:9.2f} {p99:9.2f} {mpc.layout.nz:6d}")


if __name__ == "__main__":
    main()
