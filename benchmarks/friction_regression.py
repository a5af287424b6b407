"""Friction estimation (seed chapter 4) on SMDRA: per-material error of the patch regressor.

Usage::

    python benchmarks/friction_regression.py [--steps 600] [--seeds 0 1 2] [--data DIR]

Trains :func:`yori.learning.friction.train_friction` on the 8:1:1 scene split of each seed and
prints, for the held-out scenes, each material's mean absolute error against the constant
baseline (the training mean), the mean over materials (the dataset README's score), the share
of held-out surfaces whose true friction holds the grip the estimate asks for (safety factor
3), and the training wall time.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from yori.learning.friction import TrainConfig, train_friction
from yori.learning.smdra import load_patches


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=600)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--data", default=None, help="SMDRA folder (default: $YORI_SMDRA)")
    args = ap.parse_args()
    t0 = time.perf_counter()
    patches = load_patches(args.data)
    print(f"{len(patches)} patches loaded in {time.perf_counter() - t0:.1f} s")
    rows: dict[str, list[tuple[float, float]]] = {}
    summary = []
    for seed in args.seeds:
        train, _val, test = patches.split(seed=seed)
        start = time.perf_counter()
        model, _ = train_friction(train, TrainConfig(steps=args.steps, seed=seed))
        wall = time.perf_counter() - start
        score = model.evaluate(test)
        for name, (mae, base, _n) in score.per_material.items():
            rows.setdefault(name, []).append((mae, base))
        summary.append(
            (seed, score.mae, score.baseline_mae, score.holds, score.baseline_holds, wall)
        )
    print("\n| material | model MAE | constant MAE |\n|---|---|---|")
    for name, vals in sorted(rows.items()):
        m, b = np.mean([v[0] for v in vals]), np.mean([v[1] for v in vals])
        print(f"| {name} | {m:.3f} | {b:.3f} |")
    print("\n| seed | mean over materials | constant | grips that hold | constant's | train s |")
    print("|---|---|---|---|---|---|")
    for seed, mae, base, holds, bholds, wall in summary:
        print(f"| {seed} | {mae:.3f} | {base:.3f} | {holds:.0%} | {bholds:.0%} | {wall:.1f} |")


if __name__ == "__main__":
    main()
