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
(firmware models, frames, driver checks; MuJoCo behind them). On a terminal a progress bar
shows the file, level and step being checked and the time left; piped (or ``--quiet``) only
the report is printed; ``--json`` prints the progress as JSON lines and the JSON report last.
Exit codes: 0 valid, 2 invalid input, 3 infeasible plan.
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
    p.add_argument(
        "--quiet", action="store_true", help="no progress display, only the report (as piped)"
    )
    p.add_argument(
        "--json",
        action="store_true",
        help="progress (file, level, step) as JSON lines, then the JSON report as the last line",
    )
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    import os
    from pathlib import Path

    from yori.commands._progress import choose_mode
    from yori.commands._validate_progress import ValidateProgress
    from yori.engine.validation.checks import levels_up_to, validate_files
    from yori.engine.validation.progress import watching
    from yori.engine.validation.report_format import render
    from yori.exceptions import EXIT_INVALID

    if args.jobs < 0:
        print(f"yori-cli validate: --jobs must be 0 or more, got {args.jobs}", file=sys.stderr)
        return EXIT_INVALID
    if args.json and args.format != "text":
        print(f"yori-cli validate: --json prints the JSON report; drop --format {args.format}",
              file=sys.stderr)  # fmt: skip
        return EXIT_INVALID
    jobs = args.jobs or os.cpu_count() or 1
    files = [Path(f) for f in args.files]
    display = ValidateProgress(choose_mode(args.quiet, args.json), files, levels_up_to(args.level))
    try:
        with watching(display.listener):
            report = validate_files(files, level=args.level, jobs=jobs, backend=args.backend)
    finally:
        display.close()
    if args.json:
        display.summary(render(report, "json"))
        return report.exit_code
    from yori.telemetry.text import shown

    print(shown(render(report, args.format)), file=sys.stdout)
    return report.exit_code
