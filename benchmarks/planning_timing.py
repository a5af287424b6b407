"""Planning solve times: TOPP-RA per path and the jerk/time NLP on the seed scenario.

Usage:
    python benchmarks/planning_timing.py [--repeats 5]

Prints min / median wall time over ``--repeats`` runs (after one warm-up run) of: TOPP-RA on the
seed reference path (velocity, acceleration and RNEA torque limits, 201 grid points), the
jerk/time NLP (N=50 x 6 joints, DAQP and OSQP QP back ends) warm-started from TOPP-RA, and the
two minimum-jerk planners.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from yori.planning.jerk_time_nlp import JerkTimeSettings, optimize_jerk_time
from yori.planning.limits import JointLimits
from yori.planning.min_jerk import min_jerk_stop_at_vias, min_jerk_through_vias
from yori.planning.scenario import SeedScenario
from yori.planning.toppra_param import toppra_parameterize
from yori.robot.model import RobotModel


def _bench(fn: Callable[[], object], repeats: int) -> tuple[float, float]:
    fn()
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return min(ts), statistics.median(ts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    sc = SeedScenario()
    model = RobotModel.load(payloads={sc.arm: sc.payload_kg})
    lim = JointLimits.from_description(sc.joint_names, torque="continuous")
    path = sc.reference_path()
    keys = sc.key_configurations()
    tp = toppra_parameterize(path, lim, model)
    fv = tp.times[int(np.argmin(np.linalg.norm(tp.q - keys[1], axis=1)))] / tp.duration
    cases: dict[str, Callable[[], object]] = {
        "TOPP-RA (vel+acc+torque, 201 grid)": lambda: toppra_parameterize(path, lim, model),
        "TOPP-RA (vel+acc only)": lambda: toppra_parameterize(path, lim),
        "NLP N=50 x 6, DAQP": lambda: optimize_jerk_time(tp, lim, model, vias=[(fv, keys[1])]),
        "NLP N=50 x 6, OSQP": lambda: optimize_jerk_time(
            tp, lim, model, vias=[(fv, keys[1])], settings=JerkTimeSettings(qp_solver="osqp")
        ),
        "min jerk stop at via (fit T)": lambda: min_jerk_stop_at_vias(
            keys, sc.joint_names, limits=lim, model=model
        ),
        "min jerk through via (opt.)": lambda: min_jerk_through_vias(
            keys, sc.joint_names, limits=lim, model=model
        ),
    }
    res = optimize_jerk_time(tp, lim, model, vias=[(fv, keys[1])])
    print(f"{'case':38s} {'min [s]':>8s} {'median [s]':>10s}")
    for name, fn in cases.items():
        lo, med = _bench(fn, args.repeats)
        print(f"{name:38s} {lo:8.3f} {med:10.3f}")
    print(f"NLP: {res.qp_solves} QP solves, T = {res.duration:.3f} s")


if __name__ == "__main__":
    main()
