"""Fingerprint every planned step of the shipped dishes, to prove a refactor changed no plan.

Plans each dish with ``Cell.predict()`` and hashes, per skill call, every segment's label,
duration and trajectory knots (bit for bit). ``--save FILE`` writes the fingerprints;
``--compare FILE`` prints, per dish, how many steps are identical to a saved run::

    python benchmarks/plan_fingerprint.py --save before.json     # on the old code
    python benchmarks/plan_fingerprint.py --compare before.json  # on the new code
"""

from __future__ import annotations

import argparse
import hashlib
import json
import time
from pathlib import Path

import numpy as np

from yori.engine.cell import Cell

ROOT = Path(__file__).resolve().parents[1]
DISHES = (
    "warmup",
    "steak_frites",
    "tomato_penne_pasta",
    "spicy_fried_chicken",
    "brownie",
    "receive_box",
)


def fingerprint(recipe: Path) -> list[str]:
    """One hex digest per predicted skill call (``error: ...`` for a call that failed)."""
    rows = []
    for step in Cell.from_recipe(recipe).predict():
        if step.plan is None:
            rows.append(f"error: {step.error}")
            continue
        h = hashlib.sha1(step.call.label.encode())
        for seg in step.plan.segments:
            h.update(seg.label.encode())
            h.update(np.float64(seg.duration).tobytes())
            if seg.trajectory is not None:
                h.update(np.ascontiguousarray(seg.trajectory.q).tobytes())
        h.update(np.ascontiguousarray(step.plan.q_end).tobytes())
        rows.append(h.hexdigest())
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--save", type=Path, help="write the fingerprints to this JSON file")
    parser.add_argument("--compare", type=Path, help="compare with fingerprints saved earlier")
    args = parser.parse_args()
    saved = json.loads(args.compare.read_text()) if args.compare else {}
    found: dict[str, list[str]] = {}
    print(f"| dish | steps | plan s | identical to {args.compare or '-'} |")
    print("|---|---|---|---|")
    for dish in DISHES:
        t0 = time.perf_counter()
        rows = found[dish] = fingerprint(ROOT / "recipes" / f"{dish}.yaml")
        took = time.perf_counter() - t0
        old = saved.get(dish)
        same = (
            "-"
            if old is None
            else f"{sum(a == b for a, b in zip(old, rows, strict=False))}/{len(old)}"
        )
        print(f"| {dish} | {len(rows)} | {took:.1f} | {same} |")
    if args.save:
        args.save.write_text(json.dumps(found, indent=1))


if __name__ == "__main__":
    main()
