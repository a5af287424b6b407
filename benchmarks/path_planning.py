"""Collision-free joint paths: state check cost, RRTConnect times, success, path length.

Usage:
    python benchmarks/path_planning.py [--queries 200] [--budget 2.0] [--seed 1]

On the shipped kitchen (Steak Frites' cell, every tool and object where the layout parks it):

- the whole-robot state check (:meth:`CollisionChecker.valid`: arm-arm, arm-self, robot and
  load against the cell) in microseconds per state, over random configurations, empty-handed
  and with a box held in the left hand;
- ``--queries`` seeded random queries per group with large waist turns (>= 1.5 rad): one arm +
  waist (the other arm somewhere the whole waist range clears) and both arms + waist with a
  box held in the left hand. Per group: success rate, planning time (median, p95, max; all
  queries, and those the straight motion does not solve), path length over the straight
  joint distance after simplification, the planner's states before simplification and the
  segments the dense re-check repaired.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from yori.engine.cell import Cell
from yori.planning.paths import PathPlanner

RECIPE = Path(__file__).resolve().parents[1] / "recipes" / "steak_frites.yaml"
LEFT = [0, 1, 2, 3, 4, 5]
RIGHT = [6, 7, 8, 9, 10]


def _box_on_left(ch: Any, q: np.ndarray) -> dict[str, np.ndarray]:
    import mujoco

    m, d = ch.model, ch.data
    d.qpos[ch._qadr_array] = q
    mujoco.mj_kinematics(m, d)
    b = m.body("left_link6").id
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = d.xmat[b].reshape(3, 3), d.xpos[b]
    off = np.eye(4)
    off[2, 3] = 0.16  # the box's centre 16 cm out along the tool axis
    return {"box": T @ off}


def _state_cost(ch: Any, lim: Any, rng: np.random.Generator) -> None:
    qs = rng.uniform(lim.lower, lim.upper, (3000, 11))
    for label, carried, holders in (
        ("empty-handed", {}, {}),
        ("box in the left hand", _box_on_left(ch, np.zeros(11)), {"box": "left"}),
    ):
        query = ch.state_query(np.zeros(11), carried, holders)
        t0, c0 = time.perf_counter(), time.process_time()
        ok = [ch.valid(q, query) for q in qs]
        us = (time.perf_counter() - t0) / len(qs) * 1e6
        cpu = (time.process_time() - c0) / len(qs) * 1e6
        print(
            f"state check, {label:22s} {us:6.1f} us/state wall, {cpu:6.1f} us CPU "
            f"({np.mean(ok):.0%} valid)"
        )


def _queries(ch: Any, lim: Any, group: str, n: int, rng: np.random.Generator) -> list[Any]:
    """(start, goal, carried, holders) with large waist turns, start and goal valid."""
    waists = np.linspace(lim.lower[0], lim.upper[0], 31)
    out: list[Any] = []
    free = ch.state_query(np.zeros(11), {}, {})
    while len(out) < n:
        base = rng.uniform(lim.lower, lim.upper)
        if group == "left":
            if not all(ch.valid(np.r_[w, base[1:]], free) for w in waists):
                continue
            cols, carried, holders = LEFT, {}, {}
        else:
            cols = LEFT + RIGHT
            carried, holders = _box_on_left(ch, base), {"box": "left"}
        query = ch.state_query(base, carried, holders)
        if not ch.valid(base, query):
            continue
        for _ in range(200):
            goal = base.copy()
            goal[cols] = rng.uniform(lim.lower[cols], lim.upper[cols])
            if abs(goal[0] - base[0]) >= 1.5 and ch.valid(goal, query):
                out.append((base, goal, carried, holders))
                break
    return out


def _pct(x: list[float], p: float) -> float:
    return float(np.percentile(x, p)) * 1000 if x else float("nan")


def _run(pp: PathPlanner, group: str, queries: list[Any], budget: float, seed: int) -> None:
    times, searched, ratio, raw, repaired, ok = [], [], [], [], 0, 0
    cpu: list[float] = []
    failures: Counter[str] = Counter()
    for k, (a, b, carried, holders) in enumerate(queries):
        c0 = time.process_time()
        r = pp.plan(a, b, group, carried=carried, holders=holders, budget=budget, seed=seed + k)
        cpu.append(time.process_time() - c0)
        times.append(r.planning_time)
        if not r.ok:
            failures[str(r.failure)] += 1
            continue
        ok += 1
        repaired += r.repaired
        if len(r.waypoints) > 2 or r.raw_states:
            searched.append(r.planning_time)
            ratio.append(r.length / r.straight_length)
            raw.append(r.raw_states)
    n = len(queries)
    name = {"left": "left arm + waist", "both": "both arms + waist + box"}[group]
    print(
        f"{name:26s} {ok}/{n} ok ({ok / n:.1%}); all: median {_pct(times, 50):.0f} ms, "
        f"p95 {_pct(times, 95):.0f} ms, max {_pct(times, 100):.0f} ms (CPU median "
        f"{_pct(cpu, 50):.0f} ms, p95 {_pct(cpu, 95):.0f} ms)"
    )
    print(
        f"{'':26s} searched {len(searched)}: median {_pct(searched, 50):.0f} ms, p95 "
        f"{_pct(searched, 95):.0f} ms; length / straight median "
        f"{np.median(ratio) if ratio else float('nan'):.2f} (p95 "
        f"{np.percentile(ratio, 95) if ratio else float('nan'):.2f}); states before "
        f"simplification median {np.median(raw) if raw else 0:.0f}; "
        f"dense re-check repaired {repaired} segment(s)"
    )
    for text, count in failures.most_common():
        print(f"{'':26s} failed x{count}: {text}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--queries", type=int, default=200, help="queries per group")
    ap.add_argument("--budget", type=float, default=2.0, help="seconds per query")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    cell = Cell.from_recipe(RECIPE)
    ch = cell.collisions()
    ch.place(cell.initial_state().poses)
    lim = cell.limits
    rng = np.random.default_rng(args.seed)
    _state_cost(ch, lim, rng)
    pp = PathPlanner(ch, lim)
    for group in ("left", "both"):
        queries = _queries(ch, lim, group, args.queries, rng)
        _run(pp, group, queries, args.budget, args.seed)


if __name__ == "__main__":
    main()
