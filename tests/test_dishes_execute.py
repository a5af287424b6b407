"""Every shipped dish that passes validation executes to completion in the MuJoCo kitchen.

Runs ``yori-cli execute`` on each dish, then reads its MCAP log back: every step started also
succeeded (none failed or was cancelled), no fault or safe stop, and every joint stayed within
its limits (``check_joint_limits``). A dish that is not yet kinematically feasible is refused by
``execute`` before moving (exit 3); that is asserted, and its feasibility is tracked by
``tests/test_dishes_feasible.py``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.exceptions import EXIT_INFEASIBLE, EXIT_OK

RECIPES = Path(__file__).resolve().parents[1] / "recipes"
KITCHEN = Path(__file__).resolve().parents[1] / "src/yori/data/kitchens/yori_cell.yaml"
DISHES = [  # the four shipped dishes (also the feasibility test's)
    "steak_frites.yaml",
    "tomato_penne_pasta.yaml",
    "spicy_fried_chicken.yaml",
    "brownie.yaml",
]


@pytest.mark.slow
@pytest.mark.parametrize("dish", DISHES)
def test_dish_executes_and_its_log_reads_back(
    dish: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yori.kitchen.loader import load_layout
    from yori.robot.description import load_description
    from yori.telemetry.limits import check_joint_limits
    from yori.telemetry.reader import read_log

    log = tmp_path / f"{dish}.mcap"
    code = main(["execute", str(RECIPES / dish), "--record", str(log), "--quiet"])
    out = capsys.readouterr()
    if code == EXIT_INFEASIBLE:
        assert "nothing moved" in out.err and not log.exists()
        pytest.skip(f"{dish} is not kinematically feasible yet (see test_dishes_feasible.py)")
    assert code == EXIT_OK, out.out + out.err
    data = read_log(log)
    assert data.complete
    kinds = [e.kind for e in data.events]
    assert kinds[0] == "run_started" and kinds[-1] == "run_finished"
    started = {e.step_id for e in data.events if e.kind == "step_started"}
    succeeded = {e.step_id for e in data.events if e.kind == "step_succeeded"}
    assert started and started == succeeded
    assert not [
        e for e in data.events if e.kind in ("step_failed", "step_cancelled", "fault", "safe_stop")
    ]
    # plans may touch a limit; tracking may overshoot it by a few mrad (the safety guard allows
    # 0.02 rad before it trips): 5 mrad of position tolerance, none on velocity or torque
    tolerance = {"position": 0.005}
    assert check_joint_limits(data, load_description(), tolerance=tolerance) == []
    # every tool and object of the cell has its pose series, from where the kitchen puts it
    # and at least once a second to the end (a resting one is logged at 1 Hz, a moving one
    # at up to 100 Hz; the poses are looked at every 10 ms, 20 ms in a fast-forwarded wait)
    layout = load_layout(KITCHEN)
    end = max(e.t for e in data.events)
    for name in (*layout.tools(), *layout.objects()):
        series = data.poses[f"/objects/{name}/pose"]
        assert series.frame_id == "world"
        start = layout.body_pose(name)[:3, 3]
        assert np.linalg.norm(series.position[0] - start) < 0.01, name
        assert np.max(np.diff(series.t)) <= 1.021 and end - series.t[-1] <= 1.021, name
