"""Each timing law (``timing: min_jerk | toppra | jerk_time``) on the motions of the shipped dishes.

Plans each dish as shipped (minimum jerk), takes its straight joint motions (every segment
timed by ``min_jerk`` that moves; ``--motions`` of them per dish, evenly spread) with the
payload each carries, and times each again under every law with a fresh
:class:`~yori.planning.timing_law.Timer` (nothing remembered): the time to parameterise one
motion (median, p95) and the resulting motion durations (median, p95, sum, and the sum as a
share of minimum jerk's)::

    python benchmarks/timing_laws.py --motions 12
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from yori.engine.cell import Cell
from yori.planning.timing_law import TIMING_LAWS, Timer
from yori.world.loads import loaded_model, loads_of

ROOT = Path(__file__).resolve().parents[1]
DISHES = ("warmup", "steak_frites", "tomato_penne_pasta", "spicy_fried_chicken", "brownie")


def motions(dish: str, per_dish: int) -> tuple[Cell, list[tuple[np.ndarray, np.ndarray, object]]]:
    """``(q0, q1, payloads)`` of ``per_dish`` straight motions of ``dish``, evenly spread."""
    cell = Cell.from_recipe(ROOT / "recipes" / f"{dish}.yaml")
    found = []
    for step in cell.predict():
        if step.plan is None:
            continue
        for seg in step.plan.segments:
            tr = seg.trajectory
            if tr is None or tr.label not in TIMING_LAWS or tr.is_hold:
                continue
            found.append((np.array(tr.q[0]), np.array(tr.q[-1]), seg.payloads))
    pick = np.unique(np.linspace(0, len(found) - 1, min(per_dish, len(found))).round().astype(int))
    return cell, [found[i] for i in pick]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--motions", type=int, default=12, help="motions per dish")
    parser.add_argument("--laws", nargs="+", default=list(TIMING_LAWS), choices=TIMING_LAWS)
    args = parser.parse_args()
    cost: dict[str, list[float]] = {law: [] for law in args.laws}
    length: dict[str, list[float]] = {law: [] for law in args.laws}
    for dish in DISHES:
        cell, picked = motions(dish, args.motions)
        for q0, q1, payloads in picked:
            model = loaded_model(cell.robot, loads_of(payloads))
            for law in args.laws:
                timer = Timer(cell.robot, cell.limits, cell.planner.speed)
                t0 = time.perf_counter()
                traj = timer.motion(law, q0, q1, None, model)
                cost[law].append(time.perf_counter() - t0)
                length[law].append(traj.duration)
    base = sum(length["min_jerk"]) if "min_jerk" in length else float("nan")
    n = len(next(iter(length.values())))
    print(f"{n} motions of {len(DISHES)} dishes ({args.motions} per dish at most)\n")
    print(
        "| law | parameterise median [ms] | p95 [ms] | motion median [s] | p95 [s] | sum [s] | sum / min_jerk |"
    )
    print("|---|---|---|---|---|---|---|")
    for law in args.laws:
        c, d = np.array(cost[law]) * 1e3, np.array(length[law])
        print(
            f"| {law} | {np.median(c):.2f} | {np.percentile(c, 95):.2f} | {np.median(d):.3f} | "
            f"{np.percentile(d, 95):.3f} | {d.sum():.2f} | {d.sum() / base:.3f} |"
        )


if __name__ == "__main__":
    main()
