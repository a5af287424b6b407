"""ik_command: JSON-able branches that reproduce the pose by dh.py's FK."""

from __future__ import annotations

import json

import numpy as np
import pytest

from yori.exceptions import InvalidInputError, NoSolutionFound
from yori.planning.ik.cli_support import ik_command
from yori.robot.dh import MODEL_TO_DH, fk_dh


@pytest.mark.parametrize("convention", ["model", "dh"])
@pytest.mark.parametrize("arm", ["left", "right"])
def test_all_branches_reproduce_the_pose(arm: str, convention: str) -> None:
    q = np.array([0.1, 0.2, -0.7, 0.6, 0.3, -0.5])
    T = fk_dh(arm, q + MODEL_TO_DH)
    out = ik_command(arm, T[:3, 3].tolist(), T[:3, :3].tolist(), True, convention)
    json.dumps(out)  # JSON-able
    assert 1 < len(out) <= 8
    assert out[0]["within_limits"]
    for b in out:
        theta = np.array(b["q"]) + (MODEL_TO_DH if convention == "model" else 0.0)
        np.testing.assert_allclose(fk_dh(arm, theta), T, atol=1e-9)
    one = ik_command(arm, T[:3, 3].tolist(), T[:3, :3].ravel().tolist(), False, convention)
    assert len(one) == 1 and one[0] == out[0]


def test_position_only_and_errors() -> None:
    q = np.array([0.0, 0.3, -0.9, 0.5, 0.0, 0.0])
    p = fk_dh("left", q + MODEL_TO_DH)[:3, 3]
    out = ik_command("left", p.tolist(), None, True, "model")
    for b in out:
        np.testing.assert_allclose(
            fk_dh("left", np.array(b["q"]) + MODEL_TO_DH)[:3, 3], p, atol=1e-9
        )
    with pytest.raises(NoSolutionFound):
        ik_command("left", [3.0, 0.0, 0.0], None, True, "model")
    with pytest.raises(InvalidInputError, match="rotation matrix"):
        ik_command("left", p.tolist(), [1, 0, 0, 0, 1, 0, 0, 0, 2], True, "model")
    with pytest.raises(InvalidInputError, match="3 numbers"):
        ik_command("left", [0.1, 0.2], None, True, "model")


def test_cli_gives_the_engines_answer_for_a_single_arm_pose() -> None:
    """``yori-cli robot ik`` and the engine's closed-form reach (``JointPlanner``, what
    ``execute`` and the benchmarks plan with) run one solver on one pose: the same limits, the
    same branches, and the engine's pick from the home pose is the CLI's first branch, bit for
    bit."""
    from yori.planning.ik.analytic import solve_analytic
    from yori.planning.ik.limits import default_limits
    from yori.planning.joint_planner import JointPlanner, ToolTarget
    from yori.planning.limits import JointLimits
    from yori.robot.model import RobotModel

    planner = JointPlanner(RobotModel.load(), JointLimits.from_description())
    rng = np.random.default_rng(8)
    for arm in ("left", "right"):
        chain = list(planner.robot.description.chain_indices(arm))
        lo, hi = planner.limits.lower[chain], planner.limits.upper[chain]
        np.testing.assert_array_equal(np.stack(default_limits().chain(arm)), np.stack([lo, hi]))
        for k in range(8):
            q = np.zeros(11)
            q[chain] = rng.uniform(0.8 * lo, 0.8 * hi)
            T = planner.robot.fk(q, f"{arm}_tcp")
            R, goal = T[:3, :3].copy(), T[:3, 3].copy()
            ee = goal - planner.robot.description.tcp_offset * R[:, 2]  # as the engine does
            out = ik_command(arm, ee.tolist(), R.tolist(), True)
            T_ee = np.eye(4)
            T_ee[:3, :3], T_ee[:3, 3] = R, ee
            engine = solve_analytic(arm, T_ee, "model", lower=lo, upper=hi)
            assert sorted(tuple(b["q"]) for b in out) == sorted(tuple(b.q) for b in engine)
            target = ToolTarget(goal, R[:, 2].copy(), f"cli {arm} {k}", rotation=R)
            reach = planner.reach(arm, target, np.zeros(11))
            assert reach.q[chain].tolist() == out[0]["q"]
            assert min(np.max(np.abs(np.array(b["q"]) - q[chain])) for b in out) < 1e-9
