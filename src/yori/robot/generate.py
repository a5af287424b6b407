"""Regenerate ``robot.urdf`` and ``robot.xml`` from ``description.yaml``.

Usage::

    python -m yori.robot.generate          # rewrite the packaged files
    python -m yori.robot.generate --check  # exit 1 if they are out of date
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from yori.robot.description import load_description
from yori.robot.model_writers import mjcf_text, urdf_text
from yori.robot.paths import model_dir
from yori.robot.tree import build_tree

__all__ = ["generated_files", "main"]


def generated_files() -> dict[Path, str]:
    """Each generated file's path and the text it must contain."""
    desc = load_description()
    tree = build_tree(desc)
    folder = model_dir(desc.name)
    return {
        folder / "robot.urdf": urdf_text(desc, tree),
        folder / "robot.xml": mjcf_text(desc, tree),
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="only check, do not write")
    args = parser.parse_args(argv)
    stale = []
    for path, text in generated_files().items():
        if path.exists() and path.read_text(encoding="utf-8") == text:
            continue
        stale.append(path)
        if not args.check:
            path.write_text(text, encoding="utf-8")
    for path in stale:
        print(f"{'stale' if args.check else 'wrote'}: {path}")
    return 1 if (args.check and stale) else 0


if __name__ == "__main__":
    sys.exit(main())
