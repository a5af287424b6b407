"""``yori-cli validate``: a graded dry run that never touches hardware.

Usage::

    yori-cli validate recipes/steak_frites.yaml
    yori-cli validate recipes/*.yaml recipes/motions/*.yaml --level static
    yori-cli validate recipes/brownie.yaml --format junit > report.xml
    yori-cli validate recipes/*.yaml --jobs 1       # one file after another, in this process

Levels (``--level``, default ``all``): static (schema, references, resources, tool state),
kinematic, dynamic, physics; every registered level up to the requested one runs, a level only
when the ones below passed. Several files are validated side by side, one worker process per
CPU core (``--jobs``). ``--backend bear`` runs the physics level over the emulated BEAR buses
(firmware models, frames, driver checks; MuJoCo behind them). Exit codes: 0 valid, 2 invalid input, 3 infeasible plan.
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["register"]


def register(sub: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        "validate",
        help="validate recipes, motions, kitchens and robot files (no hardware)",
        description="Validate YORI files; prints path:line:col: error[CODE]: message lines.",
    )
    p.add_argument("files", nargs="+", metavar="FILE", help="files to validate")
    p.add_argument(
        "--level",
        choices=("static", "kinematic", "dynamic", "physics", "all"),
        default="all",
        help="highest check level to run (default: all registered levels)",
    )
    p.add_argument(
        "--backend",
        choices=("sim", "bear"),
        default="sim",
        help="physics level: run the dish in MuJoCo (sim) or over the emulated BEAR buses "
        "with MuJoCo behind the firmware models (bear)",
    )
    p.add_argument(
        "--format", choices=("text", "json", "junit"), default="text", help="report format"
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=0,
        metavar="N",
        help="files validated side by side in N worker processes (default 0: one per CPU core; "
        "1: one after another in this process)",
    )
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    import os
    from pathlib import Path

    from yori.engine.validation.checks import validate_files
    from yori.engine.validation.report_format import render
    from yori.exceptions import EXIT_INVALID

    if args.jobs < 0:
        print(f"yori-cli validate: --jobs must be 0 or more, got {args.jobs}", file=sys.stderr)
        return EXIT_INVALID
    jobs = args.jobs or os.cpu_count() or 1
    files = [Path(f) for f in args.files]
    report = validate_files(files, level=args.level, jobs=jobs, backend=args.backend)
    text = render(report, args.format)
    from yori.telemetry.text import shown

    print(shown(text), file=sys.stdout)
    return report.exit_code
