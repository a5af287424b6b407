"""Diagnostics: what is wrong, where (``file:line:col``) and what would be valid.

Every problem the loader, the compiler and the checks find is a :class:`Diagnostic` value, not
an exception, so one run reports all of them. Codes are stable (documented in docs/recipes.md)
and listed in :data:`CODES`; a code's first letter is its family:

* ``L`` loading (file, encoding, YAML syntax, limits, tags),
* ``S`` schema (unknown keys, types, values, versions),
* ``U`` units and dimensions,
* ``R`` references (kitchen names, motions, includes, parameters, appliance commands),
* ``C`` consistency (parallel resource conflicts, tool state along a sequence).
"""

from __future__ import annotations

import enum
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

from yori.exceptions import EXIT_INVALID, InvalidInputError

__all__ = [
    "CODES",
    "MAX_SHOWN",
    "Diagnostic",
    "DiagnosticsError",
    "Position",
    "Severity",
    "format_capped",
]


@dataclass(frozen=True, order=True)
class Position:
    """A place in a source file: 1-based line and column (0 when unknown)."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.col}"


class Severity(enum.StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


CODES: MappingProxyType[str, str] = MappingProxyType(
    {
        "L001": "file not found or not readable",
        "L002": "file too large (over 1 MB)",
        "L003": "file is not valid UTF-8 text",
        "L004": "file is empty",
        "L005": "YAML syntax error",
        "L006": "YAML tag not allowed (only plain mappings, lists and scalars)",
        "L007": "nesting too deep",
        "L008": "too many nodes after alias expansion (alias bomb?)",
        "L009": "duplicate key in a mapping",
        "L010": "top level is not a mapping",
        "S001": "unknown key",
        "S002": "missing required key",
        "S003": "wrong type",
        "S004": "invalid value",
        "S005": "unknown step kind (skill or control construct)",
        "S006": "unsupported file-format version or wrong file kind",
        "S007": "a step must have exactly one skill or control key",
        "S008": "`after:` names no earlier top-level step (or a later one, or one used twice); "
        "`after:` / `hold_max:` on a nested step",
        "U001": "unknown unit or malformed quantity",
        "U002": "unit of the wrong dimension",
        "U003": "value out of range",
        "R001": "unknown frame",
        "R002": "unknown object",
        "R003": "unknown tool",
        "R004": "unknown appliance",
        "R005": "referenced file not found",
        "R006": "reference outside the recipe root and search path",
        "R007": "include cycle",
        "R008": "unknown parameter in ${...}",
        "R009": "missing motion parameter",
        "R010": "unknown motion parameter in with:",
        "R011": "unknown appliance command or condition",
        "R012": "invalid appliance command parameter",
        "R013": "unknown arm",
        "R014": "kitchen layout could not be loaded",
        "R015": "plan too large: use: expands past the step or nesting limit",
        "C001": "parallel branches claim the same resource",
        "C002": "tool or object state inconsistent along the sequence",
        "C003": "step in a parallel branch uses another branch's arm",
        "C004": "wait until a condition no earlier step can make true",
    }
)
"""Every diagnostic code with a one-line summary (stable: never reuse a code)."""


@dataclass(frozen=True)
class Diagnostic:
    """One problem at one place; ``via``: the ``use:`` sites that led there, outermost first."""

    code: str
    message: str
    position: Position
    severity: Severity = Severity.ERROR
    via: tuple[Position, ...] = field(default=())
    exit_code: int = EXIT_INVALID

    def format(self) -> str:
        """``path:line:col: error[CODE]: message`` plus one ``note:`` line per ``use:`` site."""
        text = f"{self.position}: {self.severity.value}[{self.code}]: {self.message}"
        for site in reversed(self.via):
            text += f"\n{site}: note: expanded from here"
        return text

    def to_json(self) -> dict[str, object]:
        return {
            "code": self.code,
            "severity": self.severity.value,
            "message": self.message,
            "file": self.position.file,
            "line": self.position.line,
            "col": self.position.col,
            "via": [str(p) for p in self.via],
        }


MAX_SHOWN = 50
"""Most diagnostics of one code printed as text for one file; the rest of that code are
counted ("... and 9950 more"). Per code, so a flood of one problem never hides another (nor
the physics level's dish summary behind its per-step notes)."""


def format_capped(diagnostics: Sequence[Diagnostic], limit: int = MAX_SHOWN) -> list[str]:
    """The text lines of ``diagnostics``: up to ``limit`` of each code, in order, then how many
    more (by code)."""
    shown: Counter[str] = Counter()
    lines, rest = [], []
    for d in diagnostics:
        if shown[d.code] < limit:
            shown[d.code] += 1
            lines.append(d.format())
        else:
            rest.append(d)
    if rest:
        codes = Counter(d.code for d in rest)
        by_code = ", ".join(f"{n} {code}" for code, n in codes.most_common())
        lines.append(f"... and {len(rest)} more ({by_code})")
    return lines


class DiagnosticsError(InvalidInputError):
    """Raised by the ``*_or_raise`` helpers: carries every diagnostic; the message shows the
    first :data:`MAX_SHOWN` of them."""

    def __init__(self, diagnostics: tuple[Diagnostic, ...]) -> None:
        self.diagnostics = diagnostics
        super().__init__("\n".join(format_capped(diagnostics)))
