"""The seed's kinematics: the DH product equals the printed closed form (eq. 2.8)."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import UnknownNameError
from yori.robot import dh


def test_zero_pose_matches_reference_numbers() -> None:
    T = dh.fk_closed_form(np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [0.8436, 0.2980, 0.0], atol=5e-5)
    np.testing.assert_allclose(T[:3, 2], [1.0, 0.0, 0.0], atol=1e-12)  # tool z along +x


def test_chain_product_equals_closed_form(rng: np.random.Generator) -> None:
    for _ in range(1000):
        theta = rng.uniform(-np.pi, np.pi, 6)
        np.testing.assert_allclose(dh.fk_chain(theta), dh.fk_closed_form(theta), atol=1e-12)


def test_convention_map_round_trips(rng: np.random.Generator) -> None:
    q = rng.uniform(-2, 2, 6)
    np.testing.assert_allclose(dh.dh_to_model(dh.model_to_dh(q)), q)
    # model zero: upper arm down, forearm forward (Table 2.2): wrist centre 0.3988 m below
    home = dh.fk_dh("left", dh.model_to_dh(np.zeros(6)))
    np.testing.assert_allclose(
        home[:3, 3], [dh.A1 * np.cos(dh.THETA_OFFSET) + dh.A4, 0.298, -dh.A3], atol=1e-4
    )


def test_right_arm_is_the_mirror(rng: np.random.Generator) -> None:
    theta = rng.uniform(-1, 1, 6)
    left = dh.fk_dh("left", theta)
    flipped = theta.copy()
    flipped[0] = -theta[0]
    right = dh.fk_dh("right", flipped)
    np.testing.assert_allclose(right[:3, 3], left[:3, 3] * [1, -1, 1], atol=1e-12)
    assert np.linalg.det(right[:3, :3]) == pytest.approx(1.0)


def test_unknown_arm_lists_choices() -> None:
    with pytest.raises(UnknownNameError, match="valid: left, right"):
        dh.fk_dh("middle", np.zeros(6))
