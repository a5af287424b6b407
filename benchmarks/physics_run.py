"""The physics level's simulated run alone: its speed, and a digest of what it simulated.

Plans each dish (``Cell.predict``), then times ``Cell.execute`` on the probed kitchen exactly
as ``yori-cli validate --level physics`` runs it (the recorder as log sink, the contact probe
on every step), without the static, kinematic and dynamic levels around it. The digest hashes
every step's start, end and outcome, the simulation state at each step end (joints, every
body's position, the reference), the probe's contacts, the appliance statuses and the final
state, so two versions of the code can be compared bit for bit::

    python benchmarks/physics_run.py recipes/steak_frites.yaml            # one dish
    python benchmarks/physics_run.py                                       # the four dishes
"""

from __future__ import annotations

import hashlib
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from yori.engine.cell import Cell
from yori.engine.validation.physics_probe import Recorder, probe_backend

ROOT = Path(__file__).resolve().parents[1]
DISHES = ("steak_frites", "tomato_penne_pasta", "spicy_fried_chicken", "brownie")


def digest(recorder: Recorder, backend: Any) -> str:
    """A hash of what the run simulated (module docstring)."""
    h = hashlib.sha256()
    for sid in recorder.order:
        s = recorder.steps[sid]
        h.update(f"{sid}{s.started!r}{s.finished!r}{s.kind}{s.reason}".encode())
        for a in (s.q_end, s.xpos_end, s.xipos_end, s.q_ref_end):
            if a is not None:
                h.update(np.ascontiguousarray(a).tobytes())
    h.update(repr(recorder.contacts).encode())
    h.update(repr(sorted(recorder.appliances.items())).encode())
    h.update(np.asarray(backend.data.qpos).tobytes())
    return h.hexdigest()[:16]


def run(recipe: Path) -> str:
    """One dish's row: status, simulated s, wall s, CPU s, x real time, digest."""
    cell = Cell.from_recipe(recipe)
    predicted = cell.predict()
    recorder = Recorder()
    backend = probe_backend(cell.scene(), recorder)
    wall, cpu = time.perf_counter(), time.process_time()
    result = cell.execute(
        backend,
        log=recorder,
        realtime=False,
        progress=None,
        predicted=predicted,
        observers=(recorder.observe,),
    )
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    row = (
        f"| {cell.plan.name} | {result.status} | {result.duration:.2f} | {wall:.1f} | {cpu:.1f} "
        f"| {result.duration / wall:.1f} | {digest(recorder, backend)} |"
    )
    backend.shutdown()
    return row


def main(argv: list[str]) -> int:
    recipes = [Path(a) for a in argv] or [ROOT / "recipes" / f"{d}.yaml" for d in DISHES]
    print("| dish | status | simulated s | wall s | CPU s | x real time | digest |")
    print("|---|---|---|---|---|---|---|")
    for recipe in recipes:
        print(run(recipe), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
