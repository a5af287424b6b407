"""``yori-cli schedule``: schedule several orders of one or more recipes on the cell.

Usage::

    yori-cli schedule recipes/steak_frites.yaml --count 2
    yori-cli schedule recipes/steak_frites.yaml recipes/brownie.yaml --objective completion
    yori-cli schedule recipes/steak_frites.yaml --hold-max "steak out of the pan=30" --json

Each recipe is compiled, planned against the predicted world (``Cell.predict()``) and its
appliance waits timed on the appliance models; ``--count N`` orders of each are scheduled
together by CP-SAT (docs/scheduling.md). Prints one line per task in start order (``--arms``:
arm tasks only), then the makespan, the solver status and gap, and the time the same orders
take one after the other in file order. The schedule is checked against every rule before it
is printed. Exit codes: 0 scheduled, 2 invalid input, 3 no schedule (a recipe does not plan,
or the limits cannot be met), 5 ``ortools`` missing (``pip install 'yori[schedule]'``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError, YoriError

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "schedule",
        help="schedule several orders of recipes together (CP-SAT)",
        description="Interleave orders of one or more recipes on the cell and print the schedule.",
    )
    p.add_argument("recipes", type=Path, nargs="+", metavar="RECIPE", help="recipe files")
    p.add_argument("--count", type=int, default=1, help="orders of each recipe (default 1)")
    p.add_argument(
        "--objective",
        choices=("makespan", "completion"),
        default="makespan",
        help="minimise the makespan or the sum of the orders' completion times",
    )
    p.add_argument("--time-limit", type=float, default=10.0, help="solver limit per solve (s)")
    p.add_argument("--seed", type=int, default=0, help="solver seed (default 0)")
    p.add_argument(
        "--hold-max",
        action="append",
        default=[],
        metavar="STEP=SECONDS",
        help="the most a step's result may wait for the next step using it (repeatable)",
    )
    p.add_argument("--no-travel", action="store_true", help="skip the waist-travel pass")
    p.add_argument("--arms", action="store_true", help="list arm tasks only")
    p.add_argument("--json", action="store_true", help="print the schedule as JSON")
    p.set_defaults(func=_run)


def _hold_max(items: list[str]) -> dict[str, float]:
    out: dict[str, float] = {}
    for item in items:
        name, eq, value = item.rpartition("=")
        try:
            seconds = float(value.strip().removesuffix("s").strip())
        except ValueError:
            seconds = -1.0
        if not eq or not name.strip() or seconds < 0:
            raise InvalidInputError(
                f"--hold-max {item!r}: write STEP=SECONDS with a step name and seconds >= 0, "
                "e.g. --hold-max 'steak out of the pan=30'"
            )
        out[name.strip()] = seconds
    return out


def _run(args: argparse.Namespace) -> int:
    from yori.scheduling import SolveOptions, solve
    from yori.scheduling.check import violations
    from yori.scheduling.from_recipe import Dish, service_graph
    from yori.scheduling.report import format_schedule, summary

    if args.count < 1 or args.count > 20:
        raise InvalidInputError(f"--count {args.count}: give 1 to 20 orders per recipe")
    if args.time_limit <= 0:
        raise InvalidInputError(f"--time-limit {args.time_limit}: give a positive time (s)")
    for path in args.recipes:
        if not path.is_file():
            raise InvalidInputError(f"{path}: no such recipe file")
    hold = _hold_max(args.hold_max)
    dishes = {
        p: Dish.from_recipe(p, hold_max=hold, strict=False) for p in dict.fromkeys(args.recipes)
    }
    named = frozenset().union(*(d.step_names for d in dishes.values()))
    unknown = sorted(set(hold) - named)
    if unknown:
        raise InvalidInputError(f"--hold-max: no recipe given has a step named {unknown}")
    orders = [
        (dishes[p], f"o{n}")
        for n, p in enumerate((p for p in args.recipes for _ in range(args.count)), start=1)
    ]
    graph = service_graph(orders)
    opts = SolveOptions(
        objective=args.objective,
        travel=not args.no_travel,
        time_limit=args.time_limit,
        deterministic_limit=2 * args.time_limit,
        seed=args.seed,
    )
    schedule = solve(graph, opts)
    bad = violations(graph, schedule, opts.tick)
    if bad:  # the solver broke a rule: a bug, not bad input
        raise YoriError(f"the schedule breaks {len(bad)} rule(s), first: {bad[0]}")
    sequential = sum(d.file_order_time for d, _ in orders)
    if args.json:
        print(json.dumps(_as_json(graph, schedule, orders, sequential), indent=2))
        return 0
    print(format_schedule(graph, schedule, waits=not args.arms))
    print()
    print(summary(schedule))
    print(
        f"in file order, one after the other: {sequential:.1f} s "
        f"(scheduled: {100 * schedule.makespan / sequential:.0f} % of that)"
    )
    return 0


def _as_json(graph: Any, schedule: Any, orders: list[Any], sequential: float) -> dict[str, Any]:
    by_id = graph.by_id()
    return {
        "orders": {o: d.name for d, o in orders},
        "status": schedule.status,
        "makespan": schedule.makespan,
        "gap": schedule.gap,
        "travel": schedule.travel,
        "solve_time": schedule.solve_time,
        "file_order_time": sequential,
        "completion": dict(schedule.completion),
        "tasks": [
            {
                "id": s.task,
                "order": by_id[s.task].order,
                "label": by_id[s.task].label,
                "kind": by_id[s.task].kind,
                "start": s.start,
                "end": s.end,
                "arms": list(schedule.arm_of(by_id[s.task])),
                "resources": sorted(by_id[s.task].resources),
                "pos": by_id[s.task].pos,
            }
            for s in schedule.ordered()
        ],
    }
