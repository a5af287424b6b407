"""Multi-order scheduling: makespan scheduled vs in file order, solve time, rescheduling latency.

Usage::

    python benchmarks/scheduler.py [--limit 10] [--orders 6] [--recipes recipes]

1. Mixed orders of the four dishes (steak frites, spicy fried chicken, tomato penne pasta,
   brownie, then again from the first), 1 to ``--orders`` of them: the CP-SAT makespan against
   running the orders one after the other, each in file order as YORI does without a schedule
   (the sum of each dish's file-order time on the appliance models).
2. Solve time against task count (30-120 tasks): random task graphs shaped like kitchen orders
   (seeded), both objectives.
3. Rescheduling latency: a service of N orders solved, then one more order arriving at
   t = 60 % of the makespan, re-solved with the started tasks frozen (1 s limit).
4. ``--service``: a simulated dinner service instead (``--arrivals``, default 4 orders over
   10 min): each order placed with the kitchen service (:class:`yori.scheduling.service.Service`)
   at its arrival on the service clock and rescheduled there, then every order executed in
   MuJoCo in the schedule's order (:mod:`yori.scheduling.execution`: the plan-time checks of
   ``yori-cli execute``, a fresh kitchen per order), MCAP logs and ``schedules.jsonl`` written to
   ``--log-dir``.

Every schedule printed is checked by ``yori.scheduling.check.violations`` (independently of the
solver): a row with a violation would raise.
"""

from __future__ import annotations

import argparse
import multiprocessing
import random
import time
from dataclasses import replace
from pathlib import Path

from yori.scheduling import Edge, Hold, SolveOptions, Task, TaskGraph, reschedule, solve
from yori.scheduling.check import violations
from yori.scheduling.from_recipe import Dish, service_graph

DISHES = ("steak_frites", "spicy_fried_chicken", "tomato_penne_pasta", "brownie")


def _checked(graph: TaskGraph, opts: SolveOptions, **kw):  # type: ignore[no-untyped-def]
    s = solve(graph, opts, **kw)
    bad = violations(graph, s)
    if bad:
        raise SystemExit(f"invalid schedule: {bad[:3]}")
    return s


def mixed_orders(recipes: Path, n_max: int, opts: SolveOptions) -> dict[str, Dish]:
    t0 = time.perf_counter()
    dishes = {name: Dish.from_recipe(recipes / f"{name}.yaml") for name in DISHES}
    print(f"(compiled, planned and timed the four dishes in {time.perf_counter() - t0:.1f} s)")
    print("\n## Mixed orders: scheduled vs one after the other in file order\n")
    print(
        "| orders | dishes | tasks | file order (s) | scheduled (s) | ratio | status | gap "
        "| 1st objective (s) | with travel (s) |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n in range(1, n_max + 1):
        names = [DISHES[k % len(DISHES)] for k in range(n)]
        graph = service_graph((dishes[d], f"o{k + 1}") for k, d in enumerate(names))
        s = _checked(graph, opts)
        seq = sum(dishes[d].file_order_time for d in names)
        short = "+".join(d.split("_")[0] for d in names)
        print(
            f"| {n} | {short} | {len(graph.tasks)} | {seq:.0f} | {s.makespan:.0f} | "
            f"{s.makespan / seq:.2f} | {s.status} | {100 * s.gap:.1f} % | "
            f"{s.first_solve_time:.2f} | {s.solve_time:.2f} |"
        )
    steak = dishes["steak_frites"]
    one = _checked(steak.order("o1"), opts)
    two = _checked(service_graph([(steak, "o1"), (steak, "o2")]), opts)
    print(
        f"\nTwo Steak Frites: one order {one.makespan:.1f} s, two {two.makespan:.1f} s: "
        f"ratio {two.makespan / one.makespan:.3f} (file order: {steak.file_order_time:.1f} s each)"
    )
    return dishes


def random_graph(n_tasks: int, rng: random.Random) -> TaskGraph:
    """Orders of 10 tasks: arm blocks (left, right, both, either) at one of 5 facings, appliance
    processes of 20-300 s on one of 4 appliances, a basket held from filling to emptying."""
    tasks: list[Task] = []
    edges: list[Edge] = []
    holds: list[Hold] = []
    for o in range(max(1, n_tasks // 10)):
        prev = None
        basket: list[str] = []
        for k in range(10):
            tid = f"o{o}/{k}"
            if k % 3 == 2:
                dev = f"appliance:a{rng.randrange(4)}"
                t = Task(tid, float(rng.randint(20, 300)), order=f"o{o}", kind="wait",
                         resources=frozenset({dev}))  # fmt: skip
            else:
                arms = rng.choice(("left", "left", "right", "both", "either"))
                fixed = {"left": {"left"}, "right": {"right"}, "both": {"left", "right"}}
                t = Task(tid, float(rng.randint(2, 30)), order=f"o{o}",
                         arms=frozenset(fixed.get(arms, set())), either_arm=arms == "either",
                         facing=rng.choice((0.0, 0.7, 1.2, 2.1, 2.6)))  # fmt: skip
            if 3 <= k <= 6:
                t = replace(t, resources=t.resources | {"tool:basket"})
                basket.append(tid)
            tasks.append(t)
            if prev is not None and rng.random() < 0.8:
                edges.append(Edge(prev, tid))
            prev = tid
        edges += [Edge(a, b) for a, b in zip(basket, basket[1:], strict=False)]
        holds.append(Hold("tool:basket", tuple(basket)))
    return TaskGraph(tuple(tasks), tuple(edges), tuple(holds))


def solve_times(opts: SolveOptions) -> None:
    print("\n## Solve time vs task count (random kitchen-like graphs, seed 7)\n")
    print("| tasks | objective | makespan (s) | status | gap | 1st objective (s) |")
    print("|---|---|---|---|---|---|")
    for n in (30, 60, 90, 120):
        g = random_graph(n, random.Random(7 + n))
        for objective in ("makespan", "completion"):
            o = replace(opts, objective=objective, travel=False)  # type: ignore[arg-type]
            s = _checked(g, o)
            print(
                f"| {len(g.tasks)} | {objective} | {s.makespan:.0f} | {s.status} | "
                f"{100 * s.gap:.1f} % | {s.first_solve_time:.2f} |"
            )


def rescheduling(dishes: dict[str, Dish], opts: SolveOptions) -> None:
    print("\n## Rescheduling latency: one more order at 60 % of the makespan (0.9 s budget)\n")
    print(
        "| orders before | tasks after | frozen | makespan before (s) | after (s) | latency (s) | status |"
    )
    print("|---|---|---|---|---|---|---|")
    for n in (2, 4, 5):
        names = [DISHES[k % len(DISHES)] for k in range(n + 1)]
        before = [(dishes[d], f"o{k + 1}") for k, d in enumerate(names[:n])]
        g0 = service_graph(before)
        s0 = _checked(g0, opts)
        g1 = service_graph([*before, (dishes[names[n]], f"o{n + 1}")])
        now = 0.6 * s0.makespan
        t0 = time.perf_counter()
        out = reschedule(g1, s0, now)
        latency = time.perf_counter() - t0
        assert not violations(g1, out.schedule)
        assert all(out.schedule.slots[t] == s0.slots[t] for t in out.frozen)
        print(
            f"| {n} | {len(g1.tasks)} | {len(out.frozen)} | {s0.makespan:.0f} | "
            f"{out.schedule.makespan:.0f} | {latency:.2f} | {out.schedule.status} |"
        )


DINNER = "steak_frites@0,spicy_fried_chicken@120,steak_frites@300,tomato_penne_pasta@600"


def _runs(jobs: list[tuple[str, Path]], log_dir: Path, n_jobs: int):  # type: ignore[no-untyped-def]
    """Each order's run, as it ends: one after the other, or ``n_jobs`` at once in processes
    (the runs are independent: each order in its own kitchen)."""
    from concurrent.futures import ProcessPoolExecutor, as_completed

    from yori.commands.serve import _static_checks
    from yori.scheduling.execution import execute_order

    if n_jobs <= 1:
        for oid, recipe in jobs:
            yield oid, recipe, execute_order(recipe, oid, log_dir, checks=_static_checks)
        return
    with ProcessPoolExecutor(n_jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = {
            pool.submit(execute_order, recipe, oid, log_dir, checks=_static_checks): (oid, recipe)
            for oid, recipe in jobs
        }
        for f in as_completed(futures):
            yield (*futures[f], f.result())


def dinner_service(recipes: Path, arrivals: str, log_dir: Path, n_jobs: int = 1) -> None:
    """Orders arriving over time, rescheduled at each arrival, then executed in MuJoCo."""
    from yori.scheduling.execution import measured_durations
    from yori.scheduling.service import Service

    plan = [(name, float(at)) for name, _, at in (a.partition("@") for a in arrivals.split(","))]
    clock = [0.0]
    service = Service([recipes], clock=lambda: clock[0], log=log_dir / "schedules.jsonl")
    print("\n## Dinner service: orders arriving over time, rescheduled, executed in MuJoCo\n")
    print(
        "| arrival (s) | order | dish | tasks frozen | makespan after (s) | status "
        "| latency (s) | within the 0.9 s bound |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for name, at in sorted(plan, key=lambda p: p[1]):
        clock[0] = at
        service._dish(service.resolve(name))  # compile and plan first: not rescheduling time
        t0 = time.perf_counter()
        placed = service.place(name)
        latency = time.perf_counter() - t0
        h = service.schedule()["history"][-1]
        bounded = "no: full budget" if "bounded re-solve found none" in h["reason"] else "yes"
        bounded = "(first solve)" if len(service.schedule()["history"]) == 1 else bounded
        print(
            f"| {at:.0f} | {placed[0]['id']} | {name} | {len(h['frozen'])} | "
            f"{h['makespan']:.0f} | {h['status']} | {latency:.2f} | {bounded} |"
        )
    st = service._state
    assert st.graph is not None and st.schedule is not None
    bad = violations(st.graph, st.schedule)
    if bad:
        raise SystemExit(f"invalid schedule: {bad[:3]}")
    print("\n| order | dish | scheduled (s) | file order (s) | executed (s, simulated) | status "
          "| wall (s) | log (MB) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    executed = 0.0
    measured: dict[str, float] = {}
    dish_of: dict[str, Dish] = {}
    jobs = []
    while (job := service.take()) is not None:
        jobs.append(job)
    for oid, recipe, run in _runs(jobs, log_dir, n_jobs):
        service.finished(oid, run)
        o = service.order(oid)
        executed += run.simulated
        size = Path(run.log).stat().st_size / 1e6 if run.log else 0.0
        dish_of[oid] = dish = service._dish(recipe)
        measured |= measured_durations(dish, oid, run)
        print(
            f"| {oid} | {run.dish} | {o['start']:.0f}-{o['end']:.0f} | "
            f"{dish.file_order_time:.0f} | {run.simulated:.0f} | {run.status} | "
            f"{run.wall:.0f} | {size:.1f} |"
        )
    last = max(a for _, a in plan)
    print(
        f"\nScheduled service: all {len(plan)} orders done at {st.schedule.makespan:.0f} s "
        f"(last order in at {last:.0f} s); executed one after the other: {executed:.0f} s "
        f"simulated; logs in {log_dir}"
    )
    _on_measured(st.graph, measured, dish_of)


def _on_measured(graph: TaskGraph, measured: dict[str, float], dish_of: dict[str, Dish]) -> None:
    """The schedules again, on the task durations measured in the MuJoCo runs."""
    opts = SolveOptions(time_limit=30.0, deterministic_limit=10.0, travel=False)
    own = [t for t in graph.tasks if t.id in measured]
    worst = max((abs(measured[t.id] - t.duration), t.id) for t in own)
    print(
        f"\nMeasured in MuJoCo: {len(own)} motion and command tasks; largest difference from "
        f"the predicted duration {worst[0]:.2f} s ({worst[1]}); sum predicted "
        f"{sum(t.duration for t in own):.1f} s, executed {sum(measured[t.id] for t in own):.1f} s"
    )
    whole = _checked(graph.with_durations(measured), opts)
    print(f"The service re-solved from t = 0 on the measured durations: {whole.makespan:.0f} s")
    steaks = [o for o, d in dish_of.items() if d.name == "steak_frites"][:2]
    if len(steaks) == 2:
        d = dish_of[steaks[0]]
        one = _checked(d.order(steaks[0]).with_durations(measured), opts)
        two_graph = service_graph([(d, steaks[0]), (d, steaks[1])])
        two = _checked(two_graph.with_durations(measured), opts)
        print(
            f"Two Steak Frites ({steaks[0]}, {steaks[1]}) on their measured durations: one "
            f"{one.makespan:.1f} s, two {two.makespan:.1f} s, ratio {two.makespan / one.makespan:.3f}"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--limit", type=float, default=10.0, help="CP-SAT deterministic time per solve (wall: 3x)"
    )
    ap.add_argument("--orders", type=int, default=6)
    ap.add_argument("--recipes", type=Path, default=Path(__file__).resolve().parents[1] / "recipes")
    ap.add_argument("--service", action="store_true", help="run the dinner service only")
    ap.add_argument("--arrivals", default=DINNER, help="DISH@SECONDS,... (with --service)")
    ap.add_argument("--log-dir", type=Path, default=Path("runs/service"), help="--service logs")
    ap.add_argument("--jobs", type=int, default=1, help="--service: orders executed at once")
    args = ap.parse_args()
    if args.service:
        dinner_service(args.recipes, args.arrivals, args.log_dir, args.jobs)
        return
    opts = SolveOptions(time_limit=3 * args.limit, deterministic_limit=args.limit)
    dishes = mixed_orders(args.recipes, args.orders, opts)
    solve_times(opts)
    rescheduling(dishes, opts)


if __name__ == "__main__":
    main()
