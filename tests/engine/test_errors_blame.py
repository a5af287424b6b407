"""Errors blame the right thing: a bug is an internal error (exit 1), not "infeasible"; a step
that only fails because an earlier one did is reported as skipped, naming that step."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_INFEASIBLE, EXIT_RUNTIME

HERE = Path(__file__).parent
SRC = HERE.parents[1] / "src"


def test_knock_on_failures_are_skipped_not_new_errors(capsys: pytest.CaptureFixture[str]) -> None:
    recipe = HERE / "recipes" / "knock_on.yaml"
    code = main(["validate", str(recipe), "--level", "kinematic"])
    out = capsys.readouterr().out
    assert code == EXIT_INFEASIBLE
    errors = [line for line in out.splitlines() if "error[" in line]
    assert len(errors) == 1 and "reach too far" in errors[0] and "cannot reach" in errors[0], out
    skipped = [line for line in out.splitlines() if "note[K002]" in line]
    assert len(skipped) == 2, out
    assert all("follows the failure of step 'reach too far'" in s for s in skipped)
    assert any("right after the failure" in s for s in skipped)
    assert any("right again" in s for s in skipped)
    assert "left on its own" not in out  # planned: it does not depend on the failed step


def test_execute_refusal_counts_only_the_real_failure(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    recipe = HERE / "recipes" / "knock_on.yaml"
    code = main(["execute", str(recipe), "--record", str(tmp_path / "k.mcap")])
    err = capsys.readouterr().err
    assert code == EXIT_INFEASIBLE
    assert "refusing to execute: 1 infeasible step(s)" in err
    assert err.count("note[K002]") == 2


@pytest.mark.parametrize("command", ["validate", "execute"])
def test_a_bug_in_a_skill_is_an_internal_error(command: str, tmp_path: Path) -> None:
    site = tmp_path / "site"
    shutil.copytree(HERE / "plugin_buggy", site)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(site), str(SRC)])}
    args = [str(site / "wobble.yaml")]
    args += (
        ["--level", "kinematic"]
        if command == "validate"
        else ["--record", str(tmp_path / "w.mcap")]
    )
    run = subprocess.run(
        [sys.executable, "-m", "yori.cli", command, *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
    )
    text = run.stdout + run.stderr
    assert run.returncode == EXIT_RUNTIME, text
    assert re.search(r"internal error in planning step .*wobble.*IndexError", text), text
    assert "please report" in text
    assert "infeasible" not in text
    assert "Traceback" not in text
