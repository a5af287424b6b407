"""``validate_files(..., jobs=N)`` / ``yori-cli validate --jobs N``: files validated in worker
processes give the very reports of one-after-another validation, in the order given."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.cli import main
from yori.engine.validation.checks import validate_files
from yori.exceptions import EXIT_INFEASIBLE, EXIT_INVALID

HERE = Path(__file__).resolve().parent / "recipes"
FILES = [HERE / "plan_infeasible.yaml", HERE / "heavy_transport.yaml", HERE / "physics_ok.yaml"]


def _findings(report):  # type: ignore[no-untyped-def]
    return [
        (f.path, f.levels_run, [(d.code, str(d.position), d.message) for d in f.diagnostics])
        for f in report.files
    ]


def test_workers_give_the_same_reports_in_order() -> None:
    alone = validate_files(FILES, "dynamic")
    side_by_side = validate_files(FILES, "dynamic", jobs=2)
    assert [Path(f.path).name for f in side_by_side.files] == [p.name for p in FILES]
    assert _findings(side_by_side) == _findings(alone)
    assert side_by_side.exit_code == alone.exit_code == EXIT_INFEASIBLE
    assert [f.ok for f in alone.files] == [False, False, True]


def test_cli_refuses_a_negative_job_count(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(FILES[2]), "--level", "static", "--jobs", "-1"]) == EXIT_INVALID
    assert "--jobs must be 0 or more" in capsys.readouterr().err
