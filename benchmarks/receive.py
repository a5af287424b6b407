"""Receive benchmark: seeded throws into the catch envelope, caught in the MuJoCo cell.

Usage::

    python benchmarks/receive.py [--throws 20] [--recipe tests/engine/recipes/receive_catch_zone.yaml]

Prints one row per throw (catch offset, intercept lead time, impact speed, peak impact force,
outcome) and the catch rate. The peak impact force is the box's momentum change rate over the
ticks after the latch, ``m |dv/dt - g|`` (the force the gripper puts on the box).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ROOT / "tests" / "engine" / "recipes" / "receive_catch_zone.yaml"


def run_throw(recipe: Path, seed: int) -> dict[str, Any]:
    """One seeded throw: executes the recipe with the receive skill seeded by ``seed``."""
    from yori.engine.cell import Cell, make_skill
    from yori.engine.runtime.executor import Executor
    from yori.hardware.sim import MujocoBackend, SimOptions
    from yori.skills.builtin.receive import Receive
    from yori.world.appliances import CellAppliances

    cell = Cell.from_recipe(recipe)

    def factory(call: Any) -> Any:
        return Receive(call.params, seed=seed) if call.skill == "receive" else make_skill(call)

    backend = MujocoBackend(SimOptions(scene=cell.scene()))
    backend.connect()
    box = "box"
    mass = float(cell.layout.objects()[box].mass)
    trace: list[tuple[float, np.ndarray]] = []
    write = backend.write_command

    def recording(command: Any) -> None:
        write(command)
        trace.append((float(backend.data.time), backend.object_pose(box)[:3, 3].copy()))

    backend.write_command = recording  # type: ignore[method-assign]
    try:
        ex = Executor(
            cell.plan.root, cell.context(), backend, factory, appliances=CellAppliances(cell.layout)
        )
        wall = time.perf_counter()
        result = ex.run()
        wall = time.perf_counter() - wall
    finally:
        backend.close()
    latch = next(
        (e["t"] for e in ex.events if e["kind"] == "action" and "attach" in e["name"]), None
    )
    margins = next(
        (
            dict(o.margins)
            for _, node, o in result.outcomes
            if getattr(node, "skill", "") == "receive"
        ),
        {},
    )
    peak = float("nan")
    if latch is not None and len(trace) > 3:
        t = np.array([x[0] for x in trace])
        p = np.array([x[1] for x in trace])
        v = np.gradient(p, t, axis=0)
        a = np.gradient(v, t, axis=0)
        window = (t >= latch - 0.002) & (t <= latch + 0.2)
        f = mass * np.linalg.norm(a[window] - np.array([0.0, 0.0, -9.81]), axis=1)
        peak = float(f.max()) if f.size else peak
    return {
        "seed": seed,
        "status": result.status,
        "reason": result.reason,
        "caught": result.status == "completed",
        "offset": margins.get("catch_offset_m", float("nan")),
        "lead": margins.get("intercept_lead_s", float("nan")),
        "speed": margins.get("impact_speed_m_s", float("nan")),
        "force": peak,
        "wall": wall,
        "sim": result.duration,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--throws", type=int, default=20)
    ap.add_argument("--recipe", type=Path, default=DEFAULT)
    args = ap.parse_args()
    rows = [run_throw(args.recipe, seed) for seed in range(args.throws)]
    print(
        f"{'seed':>4} {'offset m':>8} {'lead s':>7} {'v_imp m/s':>9} {'F_peak N':>8} {'wall s':>6}  outcome"
    )
    for r in rows:
        outcome = "caught" if r["caught"] else f"{r['status']}: {r['reason'][:60]}"
        print(
            f"{r['seed']:>4} {r['offset']:>8.3f} {r['lead']:>7.3f} {r['speed']:>9.2f} "
            f"{r['force']:>8.1f} {r['wall']:>6.1f}  {outcome}"
        )
    caught = sum(r["caught"] for r in rows)
    leads = [r["lead"] for r in rows if np.isfinite(r["lead"])]
    forces = [r["force"] for r in rows if np.isfinite(r["force"])]
    print(f"catch rate: {caught}/{len(rows)}")
    if leads:
        print(f"intercept lead: min {min(leads):.3f} s, median {np.median(leads):.3f} s")
    if forces:
        print(f"peak impact force: median {np.median(forces):.1f} N, max {max(forces):.1f} N")


if __name__ == "__main__":
    main()
