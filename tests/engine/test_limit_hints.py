"""A velocity, acceleration or jerk limit the dynamic level refuses says how much slower would do.

The quantities scale with a uniform speed-up to the power 1, 2 and 3, and a toss's stroke is
time-scaled by its frequency, so the largest frequency at the written amplitude is exact: the
recipe at that frequency validates, 0.01 Hz more does not.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from yori.cli import main

RECIPE = Path(__file__).parent / "recipes" / "new_user_toss.yaml"


def _validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    code = main(["validate", str(path), "--level", "dynamic", "--jobs", "1"])
    return code, capsys.readouterr().out


def test_a_toss_too_fast_names_the_frequency_that_fits(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = _validate(RECIPE, capsys)
    assert code == 3
    found = [float(f) for f in re.findall(r"keeps within it up to ([0-9.]+) Hz", out)]
    assert found and all(f < 2.0 for f in found), out
    fits = min(found)
    text = RECIPE.read_text(encoding="utf-8")
    for frequency, ok in ((fits, True), (fits + 0.01, False)):
        edited = tmp_path / f"toss_{frequency:.2f}.yaml"
        edited.write_text(text.replace("frequency: 2 Hz", f"frequency: {frequency:.2f} Hz"))
        code, out = _validate(edited, capsys)
        assert (code == 0) is ok, out
