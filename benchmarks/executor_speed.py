"""Executor speed in simulation: simulated time / wall time, with and without fast-forward.

Usage::

    python benchmarks/executor_speed.py [RECIPE ...]

Prints one row per recipe and mode: simulated seconds, wall seconds, speed-up over real time,
seconds fast-forwarded. Default recipes: the warmup demo and a 14-minute fryer heat-up wait.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WAIT = """yori: 1
kind: recipe
name: fryer_heat_up
kitchen: kitchens/yori_cell.yaml
steps:
  - appliance: {device: deep_fryer, command: heat, setpoint: 180 degC}
  - move: {arm: left, pose: ready}
  - wait: {until: deep_fryer.at_temperature, timeout: 1500 s}
  - move: {arm: left, pose: home}
"""


def main(argv: list[str]) -> int:
    from yori.engine.cell import Cell

    recipes = [Path(a) for a in argv]
    if not recipes:
        tmp = Path(tempfile.mkdtemp()) / "fryer_heat_up.yaml"
        tmp.write_text(WAIT, encoding="utf-8")
        recipes = [ROOT / "recipes" / "warmup.yaml", tmp]
    print(
        f"{'recipe':22s} {'fast-forward':>12s} {'simulated s':>12s} {'wall s':>8s} {'x real time':>12s} {'skipped s':>10s}"
    )
    for path in recipes:
        for ff in (True, False):
            if not ff and "heat_up" in path.name:
                continue  # 14 simulated minutes at 1 kHz: minutes of wall time, skip
            cell = Cell.from_recipe(path)
            start = time.perf_counter()
            result = cell.execute(fast_forward=ff)
            wall = time.perf_counter() - start
            print(
                f"{cell.plan.name:22s} {'on' if ff else 'off':>12s} {result.duration:12.2f} {wall:8.2f} "
                f"{result.duration / wall:12.1f} {result.fast_forwarded:10.1f}  ({result.status})"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
