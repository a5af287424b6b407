"""IK backends: solve time per target, success rate, starts and iterations on a fixed target set.

Usage:
    python benchmarks/ik_backends.py [--targets 200] [--seed 2024] [--backends analytic,wdls,...]

The targets are those of the acceptance test (``reachable_targets``: FK of random in-limit
configurations with the tool in front of the robot; every 5th case is a both-arm target with the
shared waist), solved from the home pose with the default options (30 seeded restarts). Each
backend is warmed up on one target first (model loading is not timed). Success is verified by
the DH closed form (1e-4 m / 1e-3 rad) as in the test.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from yori.planning.ik import make_solver
from yori.planning.ik.targets import reachable_targets
from yori.robot.dh import MODEL_TO_DH, fk_dh

_CHAIN = {"left": [0, 1, 2, 3, 4, 5], "right": [0, 6, 7, 8, 9, 10]}


def _verified(arm: str, q: np.ndarray, goal: np.ndarray) -> bool:
    T = fk_dh(arm, q[_CHAIN[arm]] + MODEL_TO_DH).copy()
    T[:3, 3] += 0.15 * T[:3, 2]
    c = (np.trace(T[:3, :3].T @ goal[:3, :3]) - 1.0) / 2.0
    rot = float(np.arccos(np.clip(c, -1.0, 1.0)))
    return bool(np.linalg.norm(T[:3, 3] - goal[:3, 3]) < 1e-4 and rot < 1e-3)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--targets", type=int, default=200)
    ap.add_argument("--seed", type=int, default=2024)
    ap.add_argument("--backends", default="analytic,wdls,mink,placo")
    args = ap.parse_args()
    cases = reachable_targets(args.targets, seed=args.seed)
    header = (
        f"{'backend':<9} {'success':>8} {'median ms':>10} {'p95 ms':>8} {'max ms':>8} "
        f"{'starts':>7} {'iter/target':>12} {'ms/iter':>8}"
    )
    print(
        f"{len(cases)} targets ({sum(len(c.targets) == 2 for c in cases)} both-arm), seed "
        f"{args.seed}"
    )
    print(header)
    print("-" * len(header))
    for name in args.backends.split(","):
        solver = make_solver(name)
        solver.solve(cases[0].targets, seed_q=np.zeros(11))  # warm-up: model loading
        times, starts, iters, ok = [], [], [], 0
        for c in cases:
            t0 = time.perf_counter()
            res = solver.solve(c.targets, seed_q=np.zeros(11))
            times.append(time.perf_counter() - t0)
            starts.append(res.starts)
            iters.append(res.iterations)
            ok += res.success and all(
                _verified(t.arm, res.q, t.pose) for t in c.targets if t.pose is not None
            )
        ms = 1e3 * np.array(times)
        print(
            f"{name:<9} {100.0 * ok / len(cases):>7.1f}% {np.median(ms):>10.2f} "
            f"{np.percentile(ms, 95):>8.2f} {ms.max():>8.1f} {np.mean(starts):>7.2f} "
            f"{np.mean(iters):>12.1f} {ms.sum() / max(sum(iters), 1):>8.3f}"
        )


if __name__ == "__main__":
    main()
