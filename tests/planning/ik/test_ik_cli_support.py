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
