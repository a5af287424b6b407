"""Planning time per step and per motion of the shipped dishes (what `validate` spends in IK,
collision checks, paths and timing for each skill call).

Usage::

    python benchmarks/planning_per_step.py [--repeat 3] [recipes/steak_frites.yaml ...]

Each dish is bound to its kitchen (``Cell.from_recipe``) and planned with ``Cell.predict``; the
time from one step's start to the next is that step's planning time (waist turns before a block
count as their own steps). A "motion" is a segment with a trajectory that moves some joint: a
step's time divided by its motions gives the time per motion. The warm-up is planned first so
that lazy imports and model loading are not counted. Prints a Markdown table: median, p95 and
max per step, and median/p95 per motion, per dish, the best of ``--repeat`` runs by total.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DISHES = ["steak_frites", "tomato_penne_pasta", "spicy_fried_chicken", "brownie"]


def _moves(plan: object) -> int:
    """Segments of a skill plan whose trajectory moves a joint by more than 1 mrad."""
    count = 0
    for seg in getattr(plan, "segments", ()):
        traj = getattr(seg, "trajectory", None)
        if traj is None:
            continue
        q = np.asarray(traj.q)
        if q.size and float(np.max(np.abs(q[-1] - q[0]))) > 1e-3:
            count += 1
    return count


def plan_times(recipe: Path) -> tuple[list[float], list[int]]:
    """Planning seconds of each step of ``recipe`` and the motions each step planned."""
    from yori.engine.cell import Cell

    cell = Cell.from_recipe(recipe)
    marks: list[float] = []
    steps = cell.predict(on_step=lambda i, n, label: marks.append(time.perf_counter()))
    marks.append(time.perf_counter())
    times = [b - a for a, b in zip(marks, marks[1:], strict=False)]
    moves = [_moves(s.plan) if s.plan is not None else 0 for s in steps]
    return times, moves


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recipes", nargs="*", type=Path)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    recipes = args.recipes or [ROOT / "recipes" / f"{d}.yaml" for d in DISHES]
    plan_times(ROOT / "recipes" / "warmup.yaml")  # imports, models, caches
    print(
        "| recipe | steps | motions | per step median / p95 / max (ms) "
        "| per motion median / p95 (ms) | total (s) |"
    )
    print("|---|---|---|---|---|---|")
    for recipe in recipes:
        runs = [plan_times(recipe) for _ in range(args.repeat)]
        times, moves = min(runs, key=lambda r: sum(r[0]))
        t = np.array(times) * 1e3
        per_motion = np.array([ti / m for ti, m in zip(t, moves, strict=True) if m > 0])
        print(
            f"| {recipe.stem} | {len(t)} | {sum(moves)} | {np.median(t):.1f} / "
            f"{np.percentile(t, 95):.1f} / {t.max():.1f} | {np.median(per_motion):.1f} / "
            f"{np.percentile(per_motion, 95):.1f} | {t.sum() / 1e3:.2f} |"
        )


if __name__ == "__main__":
    main()
