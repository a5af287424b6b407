"""The ``/run`` message: what ran, with which software, when (see ``yori.RunInfo``)."""

from __future__ import annotations

import datetime as _dt
import subprocess
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yori
from yori.telemetry.messages import stamp, to_jsonable

__all__ = ["git_sha", "run_info"]


def git_sha(where: Path | None = None) -> str | None:
    """The commit of the git checkout containing ``where`` (default: the yori package), or None.

    ``-dirty`` is appended when tracked files differ from the commit. None when git or a
    checkout is not available (a wheel install).
    """
    where = Path(yori.__file__).parent if where is None else where
    cwd = where if where.is_dir() else where.parent
    try:
        sha = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=cwd, capture_output=True, text=True, timeout=5
        )
        if sha.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "diff", "--quiet", "HEAD", "--"], cwd=cwd, capture_output=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return sha.stdout.strip() + ("-dirty" if dirty.returncode == 1 else "")


def run_info(
    start_ns: int,
    joint_names: Sequence[str],
    backend: str,
    recipe: str | Path | None,
    sha: str | None,
    details: Mapping[str, Any] | None,
) -> dict[str, Any]:
    """The ``/run`` message. ``sha`` None: detected with :func:`git_sha` (left out if unknown)."""
    start = _dt.datetime.fromtimestamp(start_ns / 1e9, tz=_dt.UTC)
    info: dict[str, Any] = {
        "timestamp": stamp(start_ns),
        "recipe": None if recipe is None else str(recipe),
        "backend": backend,
        "yori_version": yori.__version__,
        "git_sha": sha if sha is not None else git_sha(),
        "start_time": start.isoformat(timespec="microseconds"),
        "joint_names": list(joint_names),
        "details": to_jsonable(dict(details or {})),
    }
    return {k: v for k, v in info.items() if v is not None}
