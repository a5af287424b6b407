"""Load mass properties: the same centre of mass and inertia MuJoCo derives for the kitchen's
tools and objects, the parallel-axis combination, and the payload model built from them."""

from __future__ import annotations

import numpy as np
import pytest

from yori.kitchen.loader import load_default_layout
from yori.robot.model import RobotModel
from yori.world.loads import (
    Loads,
    MassProperties,
    body_mass_properties,
    combine,
    loaded_model,
    loads_of,
    payload,
)

mujoco = pytest.importorskip("mujoco")


@pytest.fixture(scope="module")
def scene() -> tuple[object, object]:
    from yori.kitchen import paths

    layout = load_default_layout()
    model = mujoco.MjModel.from_xml_path(str(paths.scene_path()))
    return layout, model


@pytest.mark.parametrize(
    "name", ["fry_basket", "induction_pan", "pot", "squeegee", "tongs", "chicken", "plate_1"]
)
def test_mass_properties_equal_mujocos_for_the_scene_bodies(scene: tuple, name: str) -> None:
    layout, model = scene
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
    spec = layout.tools().get(name) or layout.objects().get(name)
    mp = body_mass_properties(layout, name, spec.mass)
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, model.body_iquat[body])
    R = R.reshape(3, 3)
    inertia = R @ np.diag(model.body_inertia[body]) @ R.T
    assert mp.mass == pytest.approx(model.body_mass[body], rel=1e-6)
    np.testing.assert_allclose(mp.com, model.body_ipos[body], atol=1e-6)
    # capsules are modelled as cylinders of the same length: within 1 % of MuJoCo's tensor
    assert np.abs(mp.inertia - inertia).max() <= 0.01 * np.abs(inertia).max()


def test_combine_applies_the_parallel_axis_theorem() -> None:
    a = MassProperties(1.0, np.array([0.1, 0.0, 0.0]), np.zeros((3, 3)))
    b = MassProperties(1.0, np.array([-0.1, 0.0, 0.0]), np.zeros((3, 3)))
    both = combine([a, b])
    assert both.mass == 2.0
    np.testing.assert_allclose(both.com, 0.0, atol=1e-12)
    # two point masses 0.2 m apart: I_yy = I_zz = 2 * 1 kg * 0.1^2, I_xx = 0
    np.testing.assert_allclose(np.diag(both.inertia), [0.0, 0.02, 0.02], atol=1e-12)


def test_moved_rotates_the_inertia_and_places_the_centre() -> None:
    box = MassProperties(2.0, np.array([0.0, 0.0, 0.1]), np.diag([1.0, 2.0, 3.0]))
    T = np.eye(4)
    T[:3, :3] = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]  # 90 deg about z
    T[:3, 3] = [0.5, 0.0, 0.0]
    moved = box.moved(T)
    np.testing.assert_allclose(moved.com, [0.5, 0.0, 0.1])
    np.testing.assert_allclose(np.diag(moved.inertia), [2.0, 1.0, 3.0])


def test_a_loaded_model_carries_the_payloads_gravity_and_inertia() -> None:
    robot = RobotModel.load()
    q = np.zeros(robot.nq)
    q[4] = 0.7  # left wrist pitch, so the load's lever shows in the torques
    load = MassProperties(0.8, np.array([0.05, 0.0, 0.2]), np.diag([0.004, 0.004, 0.002]))
    full = loaded_model(robot, Loads({"left": payload(load)}))
    point = robot.with_payload("left", 0.8, (0.05, 0.0, 0.2))
    np.testing.assert_allclose(full.gravity(q), point.gravity(q), atol=1e-9)  # same mass, centre
    M_full, M_point = full.mass_matrix(q), point.mass_matrix(q)
    assert M_full[5, 5] > M_point[5, 5] + 1e-3  # the body's own inertia about the wrist roll
    bare = loaded_model(robot, loads_of({"left": 0.8}))  # a bare mass: at the tool point
    np.testing.assert_allclose(bare.gravity(q), robot.with_payload("left", 0.8).gravity(q))
