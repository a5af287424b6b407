"""JointPlanner.reach: the stall exit of its WDLS starts changes no answer and no message."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from yori.exceptions import NoSolutionFound
from yori.planning import joint_planner as motion
from yori.planning.joint_planner import JointPlanner, ToolTarget, Unreachable
from yori.planning.limits import JointLimits
from yori.robot.model import RobotModel


@pytest.fixture(scope="module")
def planner() -> JointPlanner:
    return JointPlanner(RobotModel.load(), JointLimits.from_description())


def _targets(planner: JointPlanner, tilt: float) -> list[ToolTarget]:
    """Tool poses of random right-arm configurations (waist fixed), the axis tilted by ``tilt``
    rad about body x (0: reachable exactly; 4 mrad: within the 10 mrad axis tolerance but not
    exactly, so WDLS stalls short of its own tolerance yet the answer counts; 1 rad: the 5-DoF
    arm cannot honour the axis)."""
    rng = np.random.default_rng(3)
    idx = planner.owned("right", False)
    lo, hi = planner.limits.lower[idx], planner.limits.upper[idx]
    c, s = np.cos(tilt), np.sin(tilt)
    tilt_x = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    out = []
    for k in range(8):
        q = np.zeros(11)
        q[idx] = rng.uniform(0.6 * lo, 0.6 * hi)
        T = planner.robot.fk(q, "right_tcp")
        out.append(ToolTarget(T[:3, 3].copy(), tilt_x @ T[:3, 2], f"target {k}"))
    return out


def _answer(planner: JointPlanner, target: ToolTarget) -> tuple[str, object]:
    try:
        return "reached", planner.reach("right", target, np.zeros(11), with_waist=False).q
    except NoSolutionFound as exc:
        return "unreachable", str(exc)


@pytest.mark.parametrize("tilt", [0.0, 0.004, 1.0])
def test_stall_exit_gives_the_answers_and_messages_of_full_starts(
    planner: JointPlanner, tilt: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    targets = _targets(planner, tilt)
    fast = [_answer(planner, t) for t in targets]
    monkeypatch.setattr(motion, "STALL", 0)  # every start runs its 200 iterations
    planner.forget()  # solved afresh, not the answers remembered with the stall exit
    full = [_answer(planner, t) for t in targets]
    kinds = {kind for kind, _ in fast}
    expected = {0.0: {"reached"}, 0.004: {"reached", "unreachable"}, 1.0: {"unreachable"}}
    assert kinds == expected[tilt]
    for (kind_a, a), (kind_b, b) in zip(fast, full, strict=True):
        assert kind_a == kind_b
        if kind_a == "reached":
            np.testing.assert_array_equal(a, b)  # bit for bit: the same plan
        else:
            assert a == b and "best residual" in str(a)


def test_unreachable_message_is_computed_once_when_read(planner: JointPlanner) -> None:
    target = _targets(planner, 1.0)[3]
    planner.forget()  # not the error an earlier test read
    with pytest.raises(Unreachable) as info:
        planner.reach("right", target, np.zeros(11), with_waist=False)
    exc = info.value
    assert exc.args == ("right arm cannot reach target 3",)  # nothing computed yet
    text = str(exc)
    assert text.startswith("right arm cannot reach target 3: best residual ")
    assert exc.args == (text,) and str(exc) == text
    copy = pickle.loads(pickle.dumps(exc))
    assert type(copy) is NoSolutionFound and str(copy) == text


def test_reach_remembers_its_answers_and_hands_out_copies(planner: JointPlanner) -> None:
    planner.forget()
    reached = next(t for t in _targets(planner, 0.0))
    first = planner.reach("right", reached, np.zeros(11), with_waist=False)
    first.q[:] = 99.0  # a caller scribbling on its answer does not change the next one
    again = planner.reach("right", reached, np.zeros(11), with_waist=False)
    assert np.abs(again.q).max() < 10.0
    assert len(planner._memo) == 1  # one solve for both
    unreachable = _targets(planner, 1.0)[3]
    for _ in range(2):
        with pytest.raises(Unreachable, match="cannot reach target 3"):
            planner.reach("right", unreachable, np.zeros(11), with_waist=False)
    assert len(planner._memo) == 2
