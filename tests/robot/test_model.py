"""Pinocchio and MuJoCo models agree with the seed's closed form, and with each other."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from yori.robot import dh
from yori.robot.description import ARMS, RobotDescription
from yori.robot.model import RobotModel
from yori.robot.paths import model_dir


@pytest.fixture(scope="module")
def mj() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(model_dir() / "robot.xml"))
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONTACT
    return model, mujoco.MjData(model)


def _random_q(desc: RobotDescription, rng: np.random.Generator) -> np.ndarray:
    return rng.uniform(desc.lower, desc.upper)


def test_pinocchio_fk_equals_closed_form(robot: RobotModel, rng: np.random.Generator) -> None:
    desc = robot.description
    for _ in range(1000):
        q = _random_q(desc, rng)
        for arm in ARMS:
            expected = dh.fk_dh(arm, dh.model_to_dh(q[list(desc.chain_indices(arm))]))
            T = robot.fk(q, f"{arm}_ee")
            np.testing.assert_allclose(T[:3, 3], expected[:3, 3], atol=1e-9)
            np.testing.assert_allclose(T[:3, :3], expected[:3, :3], atol=1e-9)


def test_mujoco_fk_equals_closed_form(
    mj, description: RobotDescription, rng: np.random.Generator
) -> None:
    model, data = mj
    base = np.array([0.0, 0.0, description.base_height])
    for _ in range(1000):
        q = _random_q(description, rng)
        data.qpos[:] = q
        mujoco.mj_kinematics(model, data)
        for arm in ARMS:
            expected = dh.fk_dh(arm, dh.model_to_dh(q[list(description.chain_indices(arm))]))
            site = model.site(f"{arm}_ee").id
            np.testing.assert_allclose(data.site_xpos[site] - base, expected[:3, 3], atol=1e-9)
            np.testing.assert_allclose(
                data.site_xmat[site].reshape(3, 3), expected[:3, :3], atol=1e-9
            )


def test_tcp_is_offset_along_tool_axis(robot: RobotModel, rng: np.random.Generator) -> None:
    q = _random_q(robot.description, rng)
    ee, tcp = robot.fk(q, "left_ee"), robot.fk(q, "left_tcp")
    np.testing.assert_allclose(tcp[:3, 3], ee[:3, 3] + 0.15 * ee[:3, 2], atol=1e-12)


@pytest.mark.parametrize("frame", ["left_ee", "right_tcp"])
def test_jacobian_equals_finite_differences(
    robot: RobotModel, rng: np.random.Generator, frame: str
) -> None:
    for _ in range(20):
        q = _random_q(robot.description, rng)
        J = robot.jacobian(q, frame)
        T0 = robot.fk(q, frame)
        eps = 1e-6
        for i in range(robot.nq):
            dq = np.zeros(robot.nq)
            dq[i] = eps
            Tp, Tm = robot.fk(q + dq, frame), robot.fk(q - dq, frame)
            v = (Tp[:3, 3] - Tm[:3, 3]) / (2 * eps)
            dR = (Tp[:3, :3] - Tm[:3, :3]) / (2 * eps) @ T0[:3, :3].T
            w = np.array([dR[2, 1], dR[0, 2], dR[1, 0]])
            np.testing.assert_allclose(J[:3, i], v, atol=1e-7)
            np.testing.assert_allclose(J[3:, i], w, atol=1e-7)


def test_rnea_equals_mujoco_inverse(robot: RobotModel, mj, rng: np.random.Generator) -> None:
    model, data = mj
    for _ in range(200):
        q = _random_q(robot.description, rng)
        v, a = rng.normal(size=11) * 2, rng.normal(size=11) * 5
        data.qpos[:], data.qvel[:], data.qacc[:] = q, v, a
        mujoco.mj_inverse(model, data)
        np.testing.assert_allclose(robot.rnea(q, v, a), data.qfrc_inverse, atol=1e-8)


def test_dynamics_terms_are_consistent(robot: RobotModel, rng: np.random.Generator) -> None:
    q = _random_q(robot.description, rng)
    v, a = rng.normal(size=11), rng.normal(size=11)
    M = robot.mass_matrix(q)
    np.testing.assert_allclose(M, M.T, atol=1e-14)
    assert np.linalg.eigvalsh(M).min() > 0
    np.testing.assert_allclose(robot.rnea(q, v, a), M @ a + robot.nonlinear(q, v), atol=1e-10)
    np.testing.assert_allclose(
        robot.nonlinear(q, v), robot.coriolis_matrix(q, v) @ v + robot.gravity(q), atol=1e-10
    )
    np.testing.assert_allclose(
        robot.rnea(q, np.zeros(11), np.zeros(11)), robot.gravity(q), atol=1e-12
    )


def test_payload_adds_its_weight_at_the_tool_point(
    robot: RobotModel, rng: np.random.Generator
) -> None:
    q = _random_q(robot.description, rng)
    loaded = robot.with_payload("right", 2.0)
    J = robot.jacobian(q, "right_tcp")
    weight = np.array([0, 0, -2.0 * 9.81, 0, 0, 0])
    np.testing.assert_allclose(loaded.gravity(q) - robot.gravity(q), -J.T @ weight, atol=1e-9)
    assert loaded.payloads == {"right": 2.0}
    assert robot.payloads == {}


def test_armature_enters_the_inertia(rng: np.random.Generator) -> None:
    plain, geared = RobotModel.load(), RobotModel.load(armature=True)
    q, a = rng.uniform(-0.5, 0.5, 11), rng.normal(size=11)
    arm = np.array([j.actuator.armature for j in plain.description.joints])
    np.testing.assert_allclose(
        geared.rnea(q, np.zeros(11), a) - plain.rnea(q, np.zeros(11), a), arm * a, atol=1e-10
    )
