"""The one root exception of YORI and its families.

Every error a user can cause or meet derives from :class:`YoriError`. Each family carries the
process exit code that ``yori-cli`` returns for it (only ``cli.py`` turns exceptions into exit
codes). Messages say what is wrong, where, and what would be valid.

Exit codes (stable, documented in docs/cli.md):

====  ==========================================================
0     success
1     runtime failure (a skill failed, a run did not complete)
2     invalid input (bad file, bad option, schema or reference error)
3     infeasible plan (unreachable, over a limit)
4     hardware unavailable or hardware fault
5     missing optional dependency (names the extra to install)
130   interrupted (SIGINT)
143   terminated (SIGTERM, SIGHUP)
====  ==========================================================
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = [
    "EXIT_FAULT",
    "EXIT_INFEASIBLE",
    "EXIT_INTERRUPTED",
    "EXIT_INVALID",
    "EXIT_MISSING_EXTRA",
    "EXIT_OK",
    "EXIT_RUNTIME",
    "EXIT_TERMINATED",
    "HardwareError",
    "InfeasibleError",
    "InternalError",
    "InvalidInputError",
    "MissingExtraError",
    "NoSolutionFound",
    "Terminated",
    "UnknownNameError",
    "YoriError",
    "closest",
]

EXIT_OK = 0
EXIT_RUNTIME = 1
EXIT_INVALID = 2
EXIT_INFEASIBLE = 3
EXIT_FAULT = 4
EXIT_MISSING_EXTRA = 5
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143


class YoriError(Exception):
    """Root of every YORI error. ``exit_code`` is what ``yori-cli`` exits with."""

    exit_code: int = EXIT_RUNTIME


class InternalError(YoriError):
    """A bug in YORI (or in a plugin skill), not a problem of the user's input: exit 1, with
    the original exception named so it can be reported."""

    exit_code = EXIT_RUNTIME

    def __init__(self, where: str, exc: BaseException) -> None:
        self.original = exc
        super().__init__(
            f"internal error in {where}: {type(exc).__name__}: {exc} "
            "(a bug, not a problem of the recipe: please report it with the recipe file)"
        )


class InvalidInputError(YoriError):
    """A file, option or value is not valid."""

    exit_code = EXIT_INVALID


class UnknownNameError(InvalidInputError, KeyError):
    """A name (joint, frame, arm, skill, ...) that does not exist; the message lists the choices."""

    def __init__(self, kind: str, name: str, choices: Iterable[str]) -> None:
        self.kind = kind
        self.name = name
        self.choices = tuple(sorted(choices))
        hint = closest(name, self.choices)
        did_you_mean = f" (did you mean {hint!r}?)" if hint else ""
        super().__init__(f"unknown {kind} {name!r}{did_you_mean}; valid: {', '.join(self.choices)}")

    def __str__(self) -> str:  # KeyError would repr() the message
        return str(self.args[0])


class InfeasibleError(YoriError):
    """A plan cannot be carried out: out of reach, over a limit, not controllable."""

    exit_code = EXIT_INFEASIBLE


class NoSolutionFound(InfeasibleError):
    """An IK or planning problem has no solution within its tolerance."""


class HardwareError(YoriError):
    """Hardware is unavailable or reported a fault."""

    exit_code = EXIT_FAULT


class MissingExtraError(YoriError, ImportError):
    """An optional dependency is missing; the message names the extra to install."""

    exit_code = EXIT_MISSING_EXTRA

    def __init__(self, package: str, extra: str) -> None:
        super().__init__(
            f"this feature needs the optional package {package!r}: pip install 'yori[{extra}]'"
        )


def closest(name: str, choices: Iterable[str]) -> str | None:
    """The choice most similar to ``name`` (for "did you mean ...?"), or None."""
    import difflib

    matches = difflib.get_close_matches(name, list(choices), n=1, cutoff=0.6)
    return matches[0] if matches else None


class Terminated(KeyboardInterrupt):
    """SIGTERM or SIGHUP arrived: the same safe stop as Ctrl-C, then exit 143.

    A :class:`KeyboardInterrupt` so that every ``except KeyboardInterrupt`` path (damping stop,
    log closing) treats it the same; ``signum`` says which signal it was.
    """

    exit_code = EXIT_TERMINATED

    def __init__(self, signum: int) -> None:
        import signal

        self.signum = signum
        super().__init__(f"terminated by {signal.Signals(signum).name}")
