"""Cost of the closed-form IK (every branch) per pose, without the backend layer's restarts.

Usage::

    python benchmarks/ik_closed_form.py [--poses 2000] [--seed 0]

Random joint vectors within +-1 rad (model convention) of each arm, their wrist-centre poses by
the DH closed form, then ``solve_analytic(arm, T)`` timed per pose (all branches, limits
flagged). Prints median, p95 and the branches found per pose.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from yori.planning.ik.analytic import solve_analytic
from yori.robot.dh import MODEL_TO_DH, fk_dh


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--poses", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    poses = []
    for k in range(args.poses):
        arm = "left" if k % 2 == 0 else "right"
        poses.append((arm, fk_dh(arm, rng.uniform(-1.0, 1.0, 6) + MODEL_TO_DH)))
    for arm, T in poses[:50]:  # warm-up
        solve_analytic(arm, T)
    times, branches = [], []
    for arm, T in poses:
        t0 = time.perf_counter()
        sol = solve_analytic(arm, T)
        times.append(time.perf_counter() - t0)
        branches.append(len(sol))
    us = sorted(t * 1e6 for t in times)
    print("| poses | median us | p95 us | branches per pose (mean) |")
    print("|---|---|---|---|")
    p95 = us[int(0.95 * (len(us) - 1))]
    print(f"| {len(us)} | {statistics.median(us):.1f} | {p95:.1f} | {np.mean(branches):.2f} |")


if __name__ == "__main__":
    main()
