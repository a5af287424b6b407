"""What checking IK goals for contact costs: per check, and per dish planned.

Plans each dish with ``Cell.predict()`` twice after a warm-up -- with the goal checks
(:mod:`yori.skills.goal_clearance`) and with them off -- and prints the planning time, how many
goal checks ran, their total time and how many answers were blocked (a search for a clear
goal). Then the cost of one check of a clear goal and of a blocked one (the fry basket's
pre-grasp from home, the left upper arm 31 mm into the pedestal)::

    python benchmarks/goal_clearance.py
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np

from yori.engine.cell import Cell
from yori.planning import clear_goal
from yori.skills import goal_clearance

ROOT = Path(__file__).resolve().parents[1]
DISHES = [
    *(
        ROOT / "recipes" / f"{d}.yaml"
        for d in ("warmup", "steak_frites", "spicy_fried_chicken", "brownie")
    ),
    ROOT / "tests" / "engine" / "recipes" / "new_user_top_level.yaml",
]


@contextmanager
def counted(on: bool) -> Iterator[dict[str, float]]:
    """Goal checks counted and timed (``on``), or switched off."""
    tally = {"checks": 0.0, "seconds": 0.0, "searches": 0.0}
    build = goal_clearance.goal_check
    search = clear_goal.clear_reach

    def timed_check(*args: Any, **kwargs: Any) -> Any:
        check = build(*args, **kwargs)
        if check is None:
            return None
        inner: Callable[[np.ndarray], tuple[str, ...]] = check.blocking

        def blocking(q: np.ndarray) -> tuple[str, ...]:
            t0 = time.perf_counter()
            try:
                return inner(q)
            finally:
                tally["checks"] += 1
                tally["seconds"] += time.perf_counter() - t0

        return clear_goal.GoalCheck(blocking, check.key, check.thorough)

    def counted_search(*args: Any, **kwargs: Any) -> Any:
        tally["searches"] += 1
        return search(*args, **kwargs)

    goal_clearance.goal_check = timed_check if on else (lambda *a, **k: None)  # type: ignore[assignment]
    clear_goal.clear_reach = counted_search  # type: ignore[assignment]
    try:
        yield tally
    finally:
        goal_clearance.goal_check = build  # type: ignore[assignment]
        clear_goal.clear_reach = search  # type: ignore[assignment]


def dish_row(recipe: Path) -> str:
    times = []
    failed = []
    tally: dict[str, float] = {}
    with counted(False):
        Cell.from_recipe(recipe).predict()  # warm-up: the checker, the render caches
    for on in (True, False):
        with counted(on) as tally_now:
            t0 = time.perf_counter()
            steps = Cell.from_recipe(recipe).predict()
            times.append(time.perf_counter() - t0)
            failed.append(sum(s.error is not None for s in steps))
        if on:
            tally = tally_now
    return (
        f"| {recipe.stem} | {times[0]:.1f} | {times[1]:.1f} | {int(tally['checks'])} | "
        f"{tally['seconds']:.2f} | {int(tally['searches'])} | {failed[0]} / {failed[1]} |"
    )


def check_costs() -> tuple[float, float]:
    """Median microseconds of one check of a clear goal and of a blocked one."""
    from yori.skills.context import APPROACH_CLEARANCE
    from yori.skills.primitives import offset

    ctx = Cell.from_recipe(DISHES[-1]).context()
    T = offset(ctx.grasp_pose("fry_basket"), along_approach=-APPROACH_CLEARANCE)
    blocked = ctx.planner.reach("left", ctx.target(T, "pre", False), ctx.state.q).q
    clear = ctx.reach("left", T, "pre", ctx.state.q, ignore=("fry_basket",), clear_of="all")
    check = goal_clearance.goal_check(ctx, "left", ("fry_basket",))
    assert check is not None
    out = []
    for q in (clear, blocked):
        check.blocking(q)  # the query prepared
        runs = []
        for _ in range(200):
            t0 = time.perf_counter()
            check.blocking(q)
            runs.append(time.perf_counter() - t0)
        out.append(statistics.median(runs) * 1e6)
    return out[0], out[1]


def main() -> None:
    print(
        "| dish | plan s (checks) | plan s (off) | goal checks | in checks s | searches "
        "| failed steps (checks / off) |"
    )
    print("|---|---|---|---|---|---|---|")
    for recipe in DISHES:
        print(dish_row(recipe))
    clear, blocked = check_costs()
    print()
    print(f"one goal check: {clear:.0f} us clear, {blocked:.0f} us blocked (median of 200)")


if __name__ == "__main__":
    main()
