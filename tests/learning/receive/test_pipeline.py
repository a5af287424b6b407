"""The demonstration pipeline on synthetic keypoint streams with known joint angles."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import InvalidInputError
from yori.learning.receive import human_model as hm
from yori.learning.receive.demo import process
from yori.learning.receive.keypoints import KeypointStream, clean, lowpass
from yori.learning.receive.retarget import ArmPlane, retarget
from yori.learning.receive.skeleton import simplify
from yori.robot.model import RobotModel


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.load()


@pytest.fixture(scope="module")
def plane(robot: RobotModel) -> ArmPlane:
    q = np.zeros(robot.nq)
    q[0], q[6] = 1.0, 1.39  # a turned waist and shoulder yaw: the plane the skill aligns
    return ArmPlane.of(robot, "right", q)


def _trial(seed: int, mitigating: bool = True, mass: float = 0.3) -> tuple:
    rng = np.random.default_rng(seed)
    trial = hm.sample_trial(rng, mitigating, mass)
    t = np.arange(-0.1, trial.flight + 0.6, 0.01)
    hand, angle, box = hm.simulate(trial, t)
    stream, truth = hm.render(hm.HumanArm(), hand, angle, box, t, rng)
    return trial, stream, truth


def test_plane_kinematics_match_the_full_model(robot: RobotModel, plane: ArmPlane) -> None:
    rng = np.random.default_rng(0)
    for _ in range(20):
        q3 = rng.uniform(plane.lower, plane.upper)
        tcp_body = robot.fk(plane.full(q3), "right_tcp")[:3, 3]
        assert np.allclose(plane.fk(q3)[2], plane.to_plane(tcp_body), atol=1e-9)
        assert plane.off_plane(tcp_body) < 1e-9
        a = plane.absolute(q3)
        back, clipped = plane.ik(plane.fk(q3)[2], a[2], a[1] - a[0])
        assert not clipped and np.allclose(back, q3, atol=1e-7)


def test_filter_has_no_lag_and_removes_noise() -> None:
    t = np.arange(0, 2, 0.01)
    x = np.sin(2 * np.pi * 1.5 * t)[:, None]
    noisy = x + np.random.default_rng(1).normal(0, 0.05, x.shape)
    y = lowpass(noisy, 100.0, 8.0)
    inner = slice(20, -20)
    assert np.sqrt(np.mean((y - x)[inner] ** 2)) < 0.02  # noise 0.05 -> under 0.02
    lag = np.argmax(np.correlate(y[:, 0], x[:, 0], "full")) - (t.size - 1)
    assert lag == 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_joint_angles_are_recovered(seed: int) -> None:
    _, stream, truth = _trial(seed)
    skel = simplify(clean(stream))
    err = np.degrees(np.angle(np.exp(1j * (skel.absolute - truth))))
    rms = np.sqrt(np.mean(err**2, axis=0))
    # 0.8 px noise and 2 % drop-outs; the hand is 15 px long, hence its larger error
    assert rms[0] < 1.0 and rms[1] < 1.0 and rms[2] < 3.0, rms
    assert np.allclose(skel.lengths, (0.30, 0.26, 0.09), atol=0.005)


def test_retargeted_tool_point_follows_the_scaled_hand(plane: ArmPlane) -> None:
    _, stream, _ = _trial(3)
    skel = simplify(clean(stream))
    rt = retarget(skel, plane)
    assert rt.scale == pytest.approx(plane.reach / 0.65, rel=0.02)
    tcp = plane.fk(rt.q)[2]
    ok = np.linalg.norm(tcp - rt.scale * skel.hand, axis=1) < 1e-6
    assert ok.mean() > 0.8  # the rest is out of reach or at a joint limit (clipped)
    assert np.all(rt.q >= plane.lower - 1e-12) and np.all(rt.q <= plane.upper + 1e-12)
    # Froude scaling: time stretched by sqrt(s)
    assert rt.times[-1] == pytest.approx((skel.times[-1] - skel.times[0]) * np.sqrt(rt.scale))


def test_torques_are_rnea_with_the_box_after_contact(robot: RobotModel, plane: ArmPlane) -> None:
    trial, stream, _ = _trial(4, mitigating=False, mass=1.25)
    d = process(stream, robot, plane, trial.box_mass)
    loaded = robot.with_payload("right", 1.25)
    idx = list(plane.index)
    for k in (0, d.contact - 1, d.contact, d.contact + 10, len(d.times) - 1):
        v, a = np.zeros(robot.nq), np.zeros(robot.nq)
        v[idx], a[idx] = d.dq[k], d.ddq[k]
        model = loaded if k >= d.contact else robot
        assert np.allclose(d.tau[k], model.rnea(plane.full(d.q[k]), v, a)[idx], atol=1e-9)
    # the derivatives are those of the angles
    assert np.allclose(d.dq[1:-1], (d.q[2:] - d.q[:-2]) / 0.02, atol=1e-9)
    # contact is when the box reaches the hand: at the throw's catch time (robot time)
    assert d.times[d.contact] == pytest.approx((trial.flight + 0.1) * np.sqrt(d.scale), abs=0.03)


def test_bad_streams_are_refused() -> None:
    _, stream, _ = _trial(5)
    conf = stream.confidence.copy()
    conf[30:60, 2] = 0.0  # the elbow unseen for 0.3 s
    bad = KeypointStream(stream.times, stream.xy, conf, stream.names, stream.pixel_size)
    with pytest.raises(InvalidInputError, match="'elbow' is missing for"):
        clean(bad)
    with pytest.raises(InvalidInputError, match="must be"):
        KeypointStream(stream.times, stream.xy[:, :3], conf, stream.names, 0.006)
