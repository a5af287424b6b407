"""``yori-cli plan``: print the expanded plan tree of a recipe, write it as DOT or SVG.

Usage::

    yori-cli plan recipes/warmup.yaml
    yori-cli plan recipes/steak_frites.yaml --dot plan.dot --svg plan.svg
    yori-cli plan recipes/brownie.yaml --json > plan.json

One line per plan node (py_trees display style): kind symbol, label, skill summary, arms,
resource claims, policy, ``file:line:col`` and, for a recipe, the planned duration of every
step from ``Cell.predict()`` (infeasible steps are marked ``INFEASIBLE`` with the reason) and
the dish's critical path. ``--svg`` runs Graphviz's ``dot`` program; without it the command
fails before writing anything, exit 5, naming what to install. Exit codes: 0 printed (even
with infeasible steps: use ``yori-cli validate`` to gate), 2 invalid recipe, 5 ``dot`` missing.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

from yori.exceptions import MissingExtraError, YoriError

__all__ = ["GraphvizMissingError", "register"]


class GraphvizMissingError(MissingExtraError):
    """``--svg`` needs the Graphviz ``dot`` program (a system package, not a Python one)."""

    def __init__(self) -> None:
        YoriError.__init__(
            self,
            "--svg needs the Graphviz 'dot' program, which is not on PATH: install Graphviz "
            "(Debian/Ubuntu: apt-get install graphviz; macOS: brew install graphviz; conda: "
            "conda install graphviz), or write --dot PATH and render it elsewhere",
        )


def register(sub: Any) -> None:
    p = sub.add_parser(
        "plan",
        help="print the expanded plan tree of a recipe (text, JSON, DOT, SVG)",
        description="Compile a recipe and show its plan tree with positions and time estimates.",
    )
    p.add_argument("file", type=Path, help="recipe (or motion) file")
    p.add_argument("--dot", type=Path, metavar="PATH", help="write the tree as Graphviz DOT")
    p.add_argument("--svg", type=Path, metavar="PATH", help="write the tree as SVG (needs dot)")
    p.add_argument("--json", action="store_true", help="print the tree as JSON instead of text")
    p.add_argument(
        "--no-estimate", action="store_true", help="skip planning (no time estimates, faster)"
    )
    p.set_defaults(func=_run)


def _dot_binary() -> str:
    found = shutil.which("dot")
    if found is None:
        raise GraphvizMissingError()
    return found


def _run(args: argparse.Namespace) -> int:
    from yori.engine.compiler.compile import compile_or_raise
    from yori.engine.compiler.render_tree import estimate, to_dot, to_json, unicode_tree

    dot_exe = _dot_binary() if args.svg is not None else None
    plan = compile_or_raise(args.file)
    times = None
    if plan.kind == "recipe" and not args.no_estimate:
        from yori.engine.cell import Cell

        cell = Cell.from_recipe(args.file)
        plan = cell.plan
        times = estimate(plan, cell.predict())
    if args.json:
        print(json.dumps(to_json(plan, times), indent=2))
    else:
        from yori.telemetry.text import shown

        print(shown(unicode_tree(plan, times)))
    dot = to_dot(plan, times)
    if args.dot is not None:
        args.dot.parent.mkdir(parents=True, exist_ok=True)
        args.dot.write_text(dot, encoding="utf-8")
        print(f"dot: {args.dot}", file=sys.stderr)
    if args.svg is not None and dot_exe is not None:
        args.svg.parent.mkdir(parents=True, exist_ok=True)
        done = subprocess.run(
            [dot_exe, "-Tsvg", "-o", str(args.svg)],
            input=dot,
            text=True,
            capture_output=True,
            check=False,
        )
        if done.returncode != 0:
            raise _DotFailed(done.stderr.strip() or f"dot exited with {done.returncode}")
        print(f"svg: {args.svg}", file=sys.stderr)
    return 0


class _DotFailed(YoriError):
    """``dot`` ran but failed (exit 1: a runtime failure, the DOT text is ours)."""

    def __init__(self, message: str) -> None:
        super().__init__(f"Graphviz dot failed: {message}")
