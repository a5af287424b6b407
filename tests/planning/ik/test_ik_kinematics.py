"""DH kinematics seam: FK equals dh.py, Jacobians equal finite differences."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import UnknownNameError
from yori.planning.ik.kinematics import FRAMES, DHKinematics
from yori.planning.ik.limits import default_limits
from yori.robot.dh import MODEL_TO_DH, fk_dh


def _log_rot_diff(R1: np.ndarray, R0: np.ndarray) -> np.ndarray:
    S = R1 @ R0.T
    return 0.5 * np.array([S[2, 1] - S[1, 2], S[0, 2] - S[2, 0], S[1, 0] - S[0, 1]])


@pytest.mark.parametrize("frame", FRAMES)
def test_jacobian_matches_finite_differences(frame: str) -> None:
    kin = DHKinematics()
    rng = np.random.default_rng(11)
    h = 1e-6
    for _ in range(20):
        q = default_limits().sample(rng)
        J = kin.jacobian(q, frame)
        T0 = kin.fk(q, frame)
        for j in range(11):
            dq = np.zeros(11)
            dq[j] = h
            Tp, Tm = kin.fk(q + dq, frame), kin.fk(q - dq, frame)
            lin = (Tp[:3, 3] - Tm[:3, 3]) / (2 * h)
            ang = _log_rot_diff(Tp[:3, :3], T0[:3, :3]) - _log_rot_diff(Tm[:3, :3], T0[:3, :3])
            np.testing.assert_allclose(J[:3, j], lin, atol=1e-8)
            np.testing.assert_allclose(J[3:, j], ang / (2 * h), atol=1e-8)


def test_fk_frames_against_dh_closed_form() -> None:
    kin = DHKinematics()
    q = np.linspace(-0.5, 0.5, 11)
    T = kin.fk(q, "right_ee")
    np.testing.assert_allclose(T, fk_dh("right", q[[0, 6, 7, 8, 9, 10]] + MODEL_TO_DH))
    Tt = kin.fk(q, "left_tcp")
    Te = fk_dh("left", q[:6] + MODEL_TO_DH)
    np.testing.assert_allclose(Tt[:3, 3], Te[:3, 3] + 0.15 * Te[:3, 2])
    # model zero = home: left ee at (0.4448, 0.298, -0.3988)
    np.testing.assert_allclose(
        kin.fk(np.zeros(11), "left_ee")[:3, 3], [0.4448, 0.298, -0.3988], atol=1e-4
    )


def test_unknown_frame() -> None:
    with pytest.raises(UnknownNameError, match="did you mean 'left_tcp'"):
        DHKinematics().fk(np.zeros(11), "left_tpc")
