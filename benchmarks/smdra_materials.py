"""Rebuild the shipped SMDRA material table and textures from a dataset copy.

Writes ``src/yori/data/friction/materials/``: one 64 x 64 RGB texture per measured material (cut
from a held-out scene of seed 0's split), the tile background, and ``materials.json`` (each
material's mean measured coefficient and its texture's mean colour). The kitchen's
``material: {smdra: NAME}`` and the grasp's friction estimate read these files, so nothing needs
the dataset at run time::

    python benchmarks/smdra_materials.py --data SMDRA_DIR      # or YORI_SMDRA=SMDRA_DIR

It prints one row per material (coefficient, colour, texture source).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from yori.learning.materials import export_materials

OUT = Path(__file__).resolve().parents[1] / "src" / "yori" / "data" / "friction" / "materials"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=None, help="SMDRA folder (default: $YORI_SMDRA)")
    ap.add_argument("--out", type=Path, default=OUT, help="output folder")
    args = ap.parse_args()
    export_materials(args.data, args.out)
    index = json.loads((args.out / "materials.json").read_text())
    print(f"{'material':16s} {'mu':>7s}  {'rgb':20s} texture from")
    for name, mu in index["friction"].items():
        rgb = " ".join(f"{c:.3f}" for c in index["rgb"][name])
        print(f"{name:16s} {mu:7.4f}  {rgb:20s} {index['textures_from'][name]}")


if __name__ == "__main__":
    main()
