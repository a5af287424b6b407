"""The friction grip in MuJoCo (seed 4.4, Fig. 4.10-4.11): the seed's IMU law and the rapid
rotation. A box held by friction alone survives the half turn when the law uses the camera's
estimate of its friction, and slips or drops when the law is given a coefficient 3x too high."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import InvalidInputError, MissingExtraError
from yori.grasping.force_law import GRAVITY, grip_forces, level_grip_force


def test_the_law_follows_the_gripper_orientation() -> None:
    m, mu = 0.2, 0.25
    w = m * GRAVITY
    level = grip_forces(m, mu, (0.0, 0.0, GRAVITY))  # weight all in the finger faces
    assert level.left == level.right == pytest.approx(3 * w / (2 * mu))
    assert level_grip_force(m, mu) == pytest.approx(3 * w / (2 * mu))
    # closing axis vertical, the grip pushing the object up along +y: it rests on the right
    side = grip_forces(m, mu, (0.0, GRAVITY, 0.0))
    assert side.dominant == "right" and side.right == pytest.approx(3 * w) and side.left == 0.0
    assert grip_forces(m, mu, (0.0, -GRAVITY, 0.0)).dominant == "left"
    # 60 degrees: shear w/2 in the faces, load w sqrt(3)/2 on the right finger
    tilt = grip_forces(m, mu, (0.0, GRAVITY * np.sin(np.pi / 3), GRAVITY * np.cos(np.pi / 3)))
    assert tilt.left == pytest.approx(3 * 0.5 * w / (2 * mu))
    assert tilt.right == pytest.approx(3 * max(0.5 * w / (2 * mu), w * np.sqrt(3) / 2))
    with pytest.raises(InvalidInputError, match="friction coefficient must be positive"):
        grip_forces(m, 0.0, (0, 0, GRAVITY))


def test_the_hold_check_names_what_would_slip() -> None:
    from yori.exceptions import InfeasibleError
    from yori.grasping.force_law import check_hold, hold_margin

    level = (0.0, 0.0, GRAVITY)
    assert hold_margin(0.2, 0.25, 0.25, level) == pytest.approx(3.0)  # the safety factor
    assert hold_margin(0.2, 0.25, 0.75, level) == pytest.approx(1.0)  # 3x too high: on the edge
    assert hold_margin(0.2, 0.25, 0.25, (0.0, GRAVITY, 0.0)) == float("inf")  # no shear
    turn = [(0.0, GRAVITY * np.sin(a), GRAVITY * np.cos(a)) for a in np.linspace(0, 3, 20)]
    assert check_hold("box", 0.2, 0.25, 0.3, turn) == pytest.approx(2.5)
    with pytest.raises(InfeasibleError, match=r"box \(200 g\) would slip .* mu 0\.900.* 0\.250"):
        check_hold("box", 0.2, 0.25, 0.9, turn)
    # the rated force caps the squeeze: sand needs more than 10 N
    assert hold_margin(0.2, 0.057, 0.057, level, max_force=10.0) < 1.0


pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def wood_estimate() -> float:
    pytest.importorskip("torch")
    from yori.grasping.camera import estimate_friction, render_object

    try:
        view = render_object("wood")
    except MissingExtraError as exc:
        pytest.skip(f"no offscreen rendering here ({exc}); set MUJOCO_GL=egl")
    assert view.depth[view.mask].mean() == pytest.approx(0.15, abs=0.005)  # metres, top face
    return estimate_friction(view)


def test_the_estimated_mu_holds_the_box_and_a_3x_too_high_one_does_not(
    wood_estimate: float,
) -> None:
    from yori.grasping.rotation import simulate_rotation
    from yori.learning.materials import material

    true_mu = material("wood").friction  # 0.233, the box's MuJoCo friction
    assert true_mu == pytest.approx(0.233, abs=0.001)
    assert 0.5 * true_mu < wood_estimate < 2.0 * true_mu
    held = simulate_rotation(0.2, true_mu, wood_estimate)
    assert not held.dropped and held.slip_mm < 0.5, held.slip_mm
    wrong = simulate_rotation(0.2, true_mu, 3.0 * true_mu)
    assert wrong.dropped or wrong.slip_mm > 2.0, wrong.slip_mm
    # position grasping holds too, with a much harder squeeze all the way (seed Fig. 4.11)
    position = simulate_rotation(0.2, true_mu, None)
    assert not position.dropped and position.slip_mm < 2.0
    assert held.peak_grip_torque < 0.5 * position.peak_grip_torque
    assert held.mean_grip_torque < 0.5 * position.mean_grip_torque


def test_a_slippery_box_drops_when_the_law_overrates_its_friction() -> None:
    from yori.grasping.rotation import simulate_rotation

    sand = 0.057
    assert simulate_rotation(0.1, sand, 3.0 * sand).dropped
    assert not simulate_rotation(0.1, sand, sand).dropped
    with pytest.raises(InvalidInputError):
        simulate_rotation(0.1, sand, -1.0)
