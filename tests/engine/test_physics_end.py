"""The physics level judges the dish, not the settling after it.

After a completed run the physics level lets the cell settle (gravity compensation and
damping, so released food comes to rest) before it checks where things ended. An arm that
still holds what it carried sags meanwhile, and the tray of fries slipped out of its grip:
reported as P007 ("fries slipped out of the left grip at t=9.45 s", 11.5 N in the finger
faces), attributed to the dispense, though the dish itself held it throughout (executed, no
slip). Slips after the run's end are not the dish's.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.cli import main

RECIPE = Path(__file__).parent / "recipes" / "new_user_dispense.yaml"


@pytest.mark.slow
def test_a_dish_ending_with_a_held_tray_passes_physics(capsys: pytest.CaptureFixture[str]) -> None:
    code = main(["validate", str(RECIPE), "--level", "physics", "--jobs", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "P007" not in out
    assert "(completed)" in out  # the dish ran to its end in the simulation
