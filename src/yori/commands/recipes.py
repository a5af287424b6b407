"""``yori-cli recipes``: the shipped dishes, as a starting point for your own.

Usage::

    yori-cli recipes list              # name, steps, description of every shipped dish
    yori-cli recipes copy warmup mine/ # mine/warmup.yaml, ready to edit and run

The dishes ship inside the package (``yori/data/recipes``), like the kitchen layouts and the
motion library they use, so a copied recipe validates and runs from any folder of a plain
``pip install``. ``copy`` never overwrites a file (``--force`` does).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path
from typing import Any

__all__ = ["dish_files", "register"]


def register(sub: Any) -> None:
    p = sub.add_parser("recipes", help="list the shipped dishes or copy one to start from")
    rsub = p.add_subparsers(dest="recipes_command", metavar="RECIPES_COMMAND")
    rsub.required = True
    ls = rsub.add_parser("list", help="the shipped dishes: name, steps, description")
    ls.set_defaults(func=_list)
    cp = rsub.add_parser("copy", help="copy a shipped dish into a folder")
    cp.add_argument("name", metavar="NAME", help="dish name (see `yori-cli recipes list`)")
    cp.add_argument("dir", type=Path, metavar="DIR", help="folder to copy it into (created)")
    cp.add_argument("--force", action="store_true", help="overwrite an existing file")
    cp.set_defaults(func=_copy)


def dish_files() -> dict[str, Path]:
    """Every shipped dish by name (its file stem)."""
    from yori.schemas import package_data_dir

    folder = package_data_dir() / "recipes"
    return {f.stem: f for f in sorted(folder.glob("*.yaml"))}


def _describe(path: Path) -> tuple[int, str]:
    import yaml

    doc = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    steps = doc.get("steps") or []
    return len(steps), " ".join(str(doc.get("description", "")).split())


def _list(args: argparse.Namespace) -> int:
    from yori.telemetry.text import shown

    dishes = dish_files()
    width = max((len(n) for n in dishes), default=4)
    for name, path in dishes.items():
        steps, text = _describe(path)
        print(shown(f"{name:{width}s}  {steps:3d} steps  {text}"))
    return 0


def _copy(args: argparse.Namespace) -> int:
    from yori.exceptions import InvalidInputError, UnknownNameError

    dishes = dish_files()
    if args.name not in dishes:
        raise UnknownNameError("dish", args.name, dishes)
    if args.dir.exists() and not args.dir.is_dir():
        raise InvalidInputError(f"{args.dir} is not a folder; give the folder to copy into")
    target = args.dir / dishes[args.name].name
    if target.exists() and not args.force:
        raise InvalidInputError(f"{target} exists; choose another folder or pass --force")
    try:
        args.dir.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(dishes[args.name], target)
    except OSError as exc:
        raise InvalidInputError(
            f"cannot copy {args.name} to {target}: {exc.strerror or exc}"
        ) from exc
    print(target)
    return 0
