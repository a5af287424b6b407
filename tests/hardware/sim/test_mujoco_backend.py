"""MujocoBackend: the command law, limits, options, determinism, objects and pushes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.backend import JointCommand
from yori.hardware.sim import MujocoBackend, SimError, SimOptions
from yori.robot.model import RobotModel
from yori.robot.paths import model_dir

N = 11


def _box_scene(tmp_path: Path, pos: str) -> Path:
    robot = model_dir() / "robot.xml"
    path = tmp_path / "scene.xml"
    path.write_text(
        f"""<mujoco>
  <include file="{robot}"/>
  <option timestep="0.0005"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05"/>
    <body name="box" pos="{pos}">
      <freejoint/>
      <geom type="box" size="0.03 0.03 0.03" mass="0.5" contype="1" conaffinity="1"/>
      <site name="grasp"/>
    </body>
  </worldbody>
</mujoco>""",
        encoding="utf-8",
    )
    return path


def _hold(sim: MujocoBackend, model: RobotModel, q: np.ndarray, ticks: int) -> None:
    """Gravity compensation + stiff PD at q for ``ticks``."""
    for _ in range(ticks):
        s = sim.read_state()
        cmd = JointCommand(
            tau_ff=model.gravity(s.q), q=q, kp=np.full(N, 200.0), kd=np.full(N, 20.0)
        )
        sim.write_command(cmd)


def test_not_connected_raises() -> None:
    with pytest.raises(SimError, match="not connected"):
        MujocoBackend().read_state()


def test_dynamics_equal_the_robot_model() -> None:
    """Free fall from rest: qacc = M^-1 (tau - g), the model the controllers use."""
    model = RobotModel.load()
    q0 = np.linspace(-0.4, 0.4, N)
    with MujocoBackend(q0=q0) as sim:
        tau = np.linspace(-2.0, 2.0, N)
        sim.write_command(JointCommand.torque(tau))
        s = sim.read_state()
    acc = np.linalg.solve(model.mass_matrix(q0), tau - model.gravity(q0))
    np.testing.assert_allclose(s.dq, acc * 0.001, rtol=2e-2, atol=1e-6)
    np.testing.assert_allclose(s.tau, tau)
    assert s.t == pytest.approx(0.001)


def test_torque_is_clipped_to_the_actuator_peak() -> None:
    with MujocoBackend() as sim:
        sim.write_command(JointCommand.torque(np.full(N, 1000.0)))
        tau = sim.read_state().tau
    peak = sim.description.effort_limit
    np.testing.assert_allclose(tau, peak)
    assert peak[0] == 67.0 and peak[4] == 10.5


def test_mode3_law_is_applied_at_the_true_state() -> None:
    q0 = np.full(N, 0.1)
    with MujocoBackend(q0=q0) as sim:
        cmd = JointCommand(tau_ff=np.ones(N), q=np.zeros(N), kp=np.full(N, 10.0))
        sim.write_command(cmd)
        np.testing.assert_allclose(sim.read_state().tau, 1.0 - 10.0 * 0.1)


def test_deterministic_with_noise_and_friction() -> None:
    opts = SimOptions(friction=True, rotor_inertia=True, encoder_noise=1e-3, seed=7)
    runs = []
    for _ in range(2):
        with MujocoBackend(opts) as sim:
            for k in range(50):
                sim.write_command(JointCommand.torque(np.full(N, np.sin(k * 0.1))))
            runs.append(sim.read_state().q)
    np.testing.assert_array_equal(runs[0], runs[1])


def test_encoder_noise_on_reported_q_only() -> None:
    with MujocoBackend(SimOptions(encoder_noise=1e-3, seed=3)) as sim:
        model = RobotModel.load()
        reported, truth = [], []
        for _ in range(300):
            _hold(sim, model, np.zeros(N), 1)
            reported.append(sim.read_state().q)
            truth.append(sim.true_state()[0])
    err = np.array(reported) - np.array(truth)
    assert 0.8e-3 < err.std() < 1.2e-3
    assert abs(err.mean()) < 2e-4


def test_friction_holds_against_small_torque() -> None:
    """Below the Coulomb friction a joint does not move; without friction it does."""
    tau = np.zeros(N)
    tau[5] = 0.04  # wrist roll has no gravity load at home; Koala friction is 0.05 N m
    moved = {}
    for friction in (False, True):
        with MujocoBackend(SimOptions(friction=friction)) as sim:
            model = RobotModel.load()
            for _ in range(200):
                s = sim.read_state()
                cmd = JointCommand(
                    tau_ff=model.gravity(s.q) + tau,
                    q=np.zeros(N),
                    kp=np.where(np.arange(N) == 5, 0.0, 200.0),
                    kd=np.where(np.arange(N) == 5, 0.0, 20.0),
                )
                sim.write_command(cmd)
            moved[friction] = abs(sim.true_state()[0][5])
    assert moved[False] > 1.0
    assert moved[True] < 1e-3


def test_payload_weighs_on_the_shoulder() -> None:
    q0 = np.zeros(N)
    q0[2] = -1.2  # upper arm raised: the payload has a lever on the shoulder pitch
    accel = {}
    for mass in (0.0, 2.0):
        with MujocoBackend(SimOptions(payloads={"left": mass}), q0=q0) as sim:
            sim.write_command(JointCommand.torque(RobotModel.load().gravity(q0)))
            accel[mass] = sim.read_state().dq[2] / 0.001
    loaded = RobotModel.load(payloads={"left": 2.0})
    with MujocoBackend(SimOptions(payloads={"left": 2.0}), q0=q0) as sim:
        np.testing.assert_allclose(sim.data.qfrc_bias, loaded.gravity(q0), atol=1e-9)
    expected = np.linalg.solve(
        loaded.mass_matrix(q0), RobotModel.load().gravity(q0) - loaded.gravity(q0)
    )[2]
    assert abs(accel[0.0]) < 1e-6
    assert accel[2.0] == pytest.approx(expected, rel=0.02)


def test_unknown_names_and_bad_period() -> None:
    with MujocoBackend() as sim:
        with pytest.raises(UnknownNameError, match="did you mean"):
            sim.object_pose("left_link66")
        with pytest.raises(UnknownNameError):
            sim.attach("left", "pan")
        with pytest.raises(UnknownNameError):
            sim.attach("middle", "pan")
    with pytest.raises(InvalidInputError, match="multiple"):
        MujocoBackend(SimOptions(dt=0.0015)).connect()


def test_attach_holds_and_detach_drops(tmp_path: Path) -> None:
    model = RobotModel.load(payloads={"left": 0.5})
    probe = MujocoBackend()
    probe.connect()
    tcp = probe.site_pose("left_tcp")[:3, 3]
    pos = f"{tcp[0]} {tcp[1]} {tcp[2] - 0.04}"
    with MujocoBackend(SimOptions(scene=_box_scene(tmp_path, pos))) as sim:
        assert sim.objects == ("box",)
        sim.attach("left", "box")
        assert sim.held("left") == "box"
        offset0 = sim.object_pose("box")[:3, 3] - sim.site_pose("left_tcp")[:3, 3]
        target = np.zeros(N)
        target[1], target[2] = 0.4, -0.5
        for k in range(600):
            _hold(sim, model, target * min(1.0, k / 400), 1)
        offset1 = sim.object_pose("box")[:3, 3] - sim.site_pose("left_tcp")[:3, 3]
        moved = np.linalg.norm(sim.site_pose("left_tcp")[:3, 3] - tcp)
        assert moved > 0.1
        # same offset in the flange frame (the flange turned, so compare in its frame)
        r = sim.site_pose("left_tcp")[:3, :3]
        r0 = probe.site_pose("left_tcp")[:3, :3]
        np.testing.assert_allclose(r.T @ offset1, r0.T @ offset0, atol=2e-3)
        z_held = sim.object_pose("box")[2, 3]
        sim.detach("left")
        assert sim.held("left") is None
        _hold(sim, model, target, 200)
        assert sim.object_pose("box")[2, 3] < z_held - 0.15


def test_a_body_held_still_falls_when_let_go(tmp_path: Path) -> None:
    """MuJoCo's sleeping would put a body welded to a still arm to sleep, and a sleeping body
    stays in mid-air once the weld is off: held bodies never sleep, so it drops."""
    model = RobotModel.load(payloads={"left": 0.5})
    probe = MujocoBackend()
    probe.connect()
    tcp = probe.site_pose("left_tcp")[:3, 3]
    pos = f"{tcp[0]} {tcp[1]} {tcp[2] - 0.04}"
    with MujocoBackend(SimOptions(scene=_box_scene(tmp_path, pos), sleep=True)) as sim:
        sim.attach("left", "box")
        for _ in range(1500):  # 1.5 s dead still (gravity compensation; friction holds it)
            sim.write_command(JointCommand.torque(model.gravity(sim.read_state().q)))
        z_held = sim.object_pose("box")[2, 3]
        sim.detach("left")
        for _ in range(200):
            sim.write_command(JointCommand.torque(model.gravity(sim.read_state().q)))
        assert sim.object_pose("box")[2, 3] < z_held - 0.15


def test_unheld_object_falls(tmp_path: Path) -> None:
    with MujocoBackend(SimOptions(scene=_box_scene(tmp_path, "1.0 0 1.0"))) as sim:
        for _ in range(300):
            sim.write_command(JointCommand.torque(np.zeros(N)))
        z = sim.object_pose("box")[2, 3]
    assert z == pytest.approx(1.0 - 0.5 * 9.81 * 0.3**2, abs=0.01)


def test_wrench_on_a_site_for_a_duration() -> None:
    """A 20 N push at the tcp for 50 ms moves the arm, and stops after 50 ticks."""
    model = RobotModel.load()
    with MujocoBackend() as sim:
        sim.apply_wrench("left_tcp", force=(0.0, 0.0, 20.0), duration=0.05)
        _hold(sim, model, np.zeros(N), 49)
        assert np.any(sim.data.xfrc_applied != 0.0)
        _hold(sim, model, np.zeros(N), 1)
        assert np.all(sim.data.xfrc_applied == 0.0)
        lifted = sim.site_pose("left_tcp")[2, 3]
    with MujocoBackend() as sim:
        _hold(sim, model, np.zeros(N), 50)
        rest = sim.site_pose("left_tcp")[2, 3]
    assert lifted > rest + 1e-3


def test_safe_stop_latches_damping_until_released() -> None:
    with MujocoBackend() as sim:
        sim.safe_stop("test")
        assert sim.stopped == "test"
        sim.write_command(JointCommand.torque(np.full(N, 5.0)))
        np.testing.assert_allclose(sim.read_state().tau[1:], 0.0, atol=1e-9)
        sim.release()
        sim.write_command(JointCommand.torque(np.full(N, 5.0)))
        np.testing.assert_allclose(sim.read_state().tau, 5.0)


def test_inject_stale_repeats_state() -> None:
    with MujocoBackend() as sim:
        sim.write_command(JointCommand.torque(np.zeros(N)))
        t = sim.read_state().t
        sim.inject_stale(2)
        for _ in range(2):
            sim.write_command(JointCommand.torque(np.zeros(N)))
            s = sim.read_state()
            assert not s.fresh and s.t == t
        sim.write_command(JointCommand.torque(np.zeros(N)))
        assert sim.read_state().fresh


def test_kitchen_scene_loads_and_an_arm_holds_a_tool() -> None:
    scene = model_dir("yori_kitchen") / "scene.xml"
    if not scene.exists():
        pytest.skip("kitchen scene not generated yet")
    model = RobotModel.load()
    with MujocoBackend(SimOptions(scene=scene)) as sim:
        assert len(sim.objects) > 0
        obj = sim.objects[0]
        z0 = sim.object_pose(obj)[2, 3]
        sim.attach("left", obj)
        _hold(sim, model, np.zeros(N), 50)
        assert sim.held("left") == obj
        assert abs(sim.object_pose(obj)[2, 3] - z0) < 0.01
        assert sim.read_state().t == pytest.approx(0.05)
