"""``yori-cli schema``: JSON Schema of every file kind, for editor completion.

Usage::

    yori-cli schema export schemas/        # recipe/motion/robot/kitchen .schema.json
    yori-cli schema show recipe            # print one schema

Point yaml-language-server at a schema with a modeline on a recipe's first line::

    # yaml-language-server: $schema=../src/yori/schemas/json/recipe.schema.json
"""

from __future__ import annotations

import argparse

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser("schema", help="export the JSON Schema of recipe/motion/robot/kitchen files")
    actions = p.add_subparsers(dest="action", metavar="ACTION")
    actions.required = True
    export = actions.add_parser("export", help="write <kind>.schema.json files into DIR")
    export.add_argument("directory", metavar="DIR", help="output directory (created if needed)")
    export.set_defaults(func=_export)
    show = actions.add_parser("show", help="print the schema of one file kind")
    show.add_argument("kind", choices=("recipe", "motion", "robot", "kitchen"))
    show.set_defaults(func=_show)


def _export(args: argparse.Namespace) -> int:
    from pathlib import Path

    from yori.engine.compiler.json_schema import export_schemas

    for path in export_schemas(Path(args.directory)):
        print(path)
    return 0


def _show(args: argparse.Namespace) -> int:
    from yori.engine.compiler.json_schema import schema_text

    print(schema_text(args.kind), end="")
    return 0
