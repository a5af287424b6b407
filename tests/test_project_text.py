"""The project's files speak of the project only.

Code, recipes, docs, README and CHANGELOG name no development machine (absolute home or work
paths, a sibling ``../shared`` folder, notes files outside the repository) and carry no talk of
how they were written (sessions, agents, helpers, "the lead"). docs/performance.md may name
the machine a figure was measured on as hardware ("2-core x86 VM"), so "VM" is allowed there
only. The seed is cited as a reference (author, title, year), never as a path.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCANNED = ("src", "recipes", "docs", "README.md", "CHANGELOG.md")
TEXT_SUFFIXES = {".py", ".md", ".yaml", ".yml", ".json", ".xml", ".urdf", ".txt", ".toml", ".cfg"}
VM_ALLOWED = {"docs/performance.md"}

RULES: dict[str, re.Pattern[str]] = {
    "absolute path": re.compile(
        r"(?<![\w.~/-])/(?:work|home|Users|root|mnt|scratch|workspace)/[\w.-]"
        r"|[A-Za-z]:\\(?:Users|work)\\"
    ),
    "sibling ../shared": re.compile(r"\.\./shared\b"),
    "notes file outside the repository": re.compile(r"\bnotes/[\w.-]+\.md\b"),
    "session talk": re.compile(r"\bsessions?\b", re.IGNORECASE),
    "agent talk": re.compile(r"\bagents?\b", re.IGNORECASE),
    "helper talk": re.compile(r"\bhelpers? (?:session|agent|worktree)s?\b|\bas a helper\b", re.I),
    "lead talk": re.compile(r"\bthe lead(?:'s)?(?! time| margin)\b", re.IGNORECASE),
    "worktree talk": re.compile(r"\bworktrees?\b|\bwip/[\w-]+", re.IGNORECASE),
    "VM talk": re.compile(r"\bVMs?\b"),
}
"""What no project file says (``VM talk`` only outside :data:`VM_ALLOWED`)."""

PENDING: dict[str, str] = {}
"""Known hits in files other people are changing now: file -> the one rule it still breaks.
An entry must still be needed (``test_pending_entries_are_still_needed``): delete it with the fix."""


@dataclass(frozen=True)
class Hit:
    path: str
    line: int
    rule: str
    text: str

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.rule}: {self.text.strip()[:120]}"


def _files(root: Path) -> list[Path]:
    out: list[Path] = []
    for name in SCANNED:
        top = root / name
        if top.is_file():
            out.append(top)
        elif top.is_dir():
            out += sorted(
                p
                for p in top.rglob("*")
                if p.is_file() and p.suffix in TEXT_SUFFIXES and "__pycache__" not in p.parts
            )
    return out


def scan(root: Path) -> list[Hit]:
    """Every line of the scanned files of ``root`` that breaks a rule."""
    hits: list[Hit] = []
    for path in _files(root):
        rel = path.relative_to(root).as_posix()
        text = path.read_text(encoding="utf-8", errors="replace")
        for number, line in enumerate(text.splitlines(), 1):
            for rule, pattern in RULES.items():
                if rule == "VM talk" and rel in VM_ALLOWED:
                    continue
                if pattern.search(line):
                    hits.append(Hit(rel, number, rule, line))
    return hits


def test_project_files_speak_of_the_project_only() -> None:
    hits = [h for h in scan(ROOT) if PENDING.get(h.path) != h.rule]
    assert not hits, "\n".join(map(str, hits))


def test_pending_entries_are_still_needed() -> None:
    found = {(h.path, h.rule) for h in scan(ROOT)}
    stale = [f"{path} ({rule})" for path, rule in PENDING.items() if (path, rule) not in found]
    assert not stale, f"fixed: remove from PENDING: {stale}"


PLANTED = {
    "absolute path": "see /work/notes/blockers.md for the details",
    "sibling ../shared": "the data lives in ../shared/data/smdra",
    "notes file outside the repository": "limits from notes/ROBOT_API.md",
    "session talk": "Plating (changed in session 4): the pan",
    "agent talk": "five agents share the machine",
    "helper talk": "re-fitted as a helper was working on it",
    "lead talk": "the executor is the lead's",
    "worktree talk": "merged from the wip/docs branch",
    "VM talk": "measured on this loaded VM",
}
CLEAN = (
    "class _Session:  # one connection to the BEAR buses",
    "Small SE(3) helpers for IK: log maps and pose errors",
    "intercept lead time 0.2 s; the lead margin is kept",
    "`/objects/<name>/pose` and /joint_states channels",
    "D. Noh, Control and Motion Planning ..., PhD dissertation, UCLA, 2024",
    "https://escholarship.org/uc/item/10w4q5ft",
    "yori-cli kitchen generate --out my_cell/ ; ~/home/ is a user's folder",
)


def _tree(tmp_path: Path, lines: list[str], where: str = "docs/notes.md") -> Path:
    path = tmp_path / where
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return tmp_path


@pytest.mark.parametrize("rule", sorted(PLANTED))
def test_scan_catches_a_planted_example(tmp_path: Path, rule: str) -> None:
    hits = scan(_tree(tmp_path, ["An honest line.", PLANTED[rule]]))
    assert [(h.path, h.line) for h in hits if h.rule == rule] == [("docs/notes.md", 2)]


def test_scan_keeps_quiet_on_project_text(tmp_path: Path) -> None:
    assert scan(_tree(tmp_path, list(CLEAN), "src/yori/module.py")) == []


def test_vm_is_allowed_in_performance_md_only(tmp_path: Path) -> None:
    line = "Machine: 2-core x86 VM, Python 3.11"
    _tree(tmp_path, [line], "docs/performance.md")
    _tree(tmp_path, [line], "README.md")
    assert [(h.path, h.rule) for h in scan(tmp_path)] == [("README.md", "VM talk")]
