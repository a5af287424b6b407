"""yori-cli: the command line. Thin: it parses, delegates, and maps errors to exit codes.

Usage::

    yori-cli robot info
    yori-cli robot fk --arm left --q 0,0,0,0,0,0 --json
    yori-cli validate recipes/steak_frites.yaml
    yori-cli execute recipes/steak_frites.yaml

Every subcommand lives in its own module ``yori.commands.<name>`` exposing
``register(subparsers)``; the parser is assembled from whatever modules are present, so a new
command is a new file, not an edit here. Decision: argparse instead of pydantic-settings'
CliApp -- no extra dependency, sub-millisecond start-up, and the options are few per command.

Only this module turns exceptions into exit codes (see :mod:`yori.exceptions`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import pkgutil
import re
import signal
import sys
from collections.abc import Sequence
from typing import Any

from yori import commands
from yori.exceptions import (
    EXIT_INTERRUPTED,
    EXIT_INVALID,
    EXIT_RUNTIME,
    EXIT_TERMINATED,
    Terminated,
    YoriError,
)

__all__ = ["build_parser", "main"]


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf|nan)"
_NEGATIVE_NUMBERS = re.compile(
    rf"^-(?:\d+\.?\d*|\.\d+|inf|nan)(?:[eE][-+]?\d+)?(?:,(?:{_NUMBER}))*$"
)
"""A negative number or a comma list of numbers starting with one (``-0.1,0.2,0.3``): an
option's value, not an option (argparse alone takes ``-0.1,0.2`` for an unknown option)."""


class _Parser(argparse.ArgumentParser):
    """argparse that reports usage errors with YORI's exit code for invalid input and takes a
    value starting with a minus sign as a value (``--q -0.1,0.2,...``)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBERS

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        self.exit(EXIT_INVALID, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The full parser, with one subcommand per module in :mod:`yori.commands`."""
    parser = _Parser(
        prog="yori-cli", description="YORI recipe engine for the dual-arm cooking robot"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{commands.__name__}.{info.name}")
        module.register(sub)
    return parser


def _raise_terminated(signum: int, frame: object) -> None:
    """SIGTERM (docker stop, systemd) and SIGHUP (the terminal went away): like Ctrl-C, the
    run takes its safe stop and closes its log, then the process exits 143."""
    raise Terminated(signum)


def _shown(exc: BaseException) -> str:
    from yori.telemetry.text import shown  # lazy: start-up stays fast

    return shown(exc)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``yori-cli``; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    signal.signal(signal.SIGTERM, _raise_terminated)
    if hasattr(signal, "SIGHUP"):
        signal.signal(signal.SIGHUP, _raise_terminated)
    try:
        code = args.func(args)
    except Terminated as exc:
        print(f"yori-cli: {exc}", file=sys.stderr)
        return EXIT_TERMINATED
    except YoriError as exc:
        print(f"yori-cli: error: {_shown(exc)}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("yori-cli: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return 0
    except Exception as exc:  # a bug, not bad input: one line unless YORI_DEBUG is set
        if os.environ.get("YORI_DEBUG"):
            raise
        print(
            f"yori-cli: internal error: {type(exc).__name__}: {_shown(exc)} "
            "(set YORI_DEBUG=1 for the traceback, and please report it)",
            file=sys.stderr,
        )
        return EXIT_RUNTIME
    return int(code or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
