"""BearBackend over the synchronous emulated buses: topology, per-bus faults, and equality of a
dish-length trajectory with the direct MuJoCo backend."""

from __future__ import annotations

import numpy as np
import pytest

from yori.exceptions import InvalidInputError
from yori.hardware.backend import JointCommand
from yori.hardware.bear.backend import BearBackend, nodes_from_description
from yori.hardware.bear.driver import BusStatus, NodeSpec
from yori.hardware.bear.emulator_bus import FaultInjector
from yori.hardware.bear.faults import FaultCode
from yori.hardware.bear.plant import RigidJointPlant
from yori.hardware.bear.registers import TorqueEnable
from yori.hardware.bear.topology import BusConfig, default_topology

NAMES = [f"j{i}" for i in range(1, 12)]
JOINTS = [NodeSpec(i, f"j{i}", 0.5, -2.0, 2.0, 6.0, 20.0) for i in range(1, 12)]


def _backend(**kw: object) -> BearBackend:
    return BearBackend(joints=JOINTS, emulate=True, plant=RigidJointPlant(NAMES), **kw)  # type: ignore[arg-type]


def _pd(n: int, q: float = 0.0) -> JointCommand:
    return JointCommand(np.zeros(n), np.full(n, q), np.zeros(n), np.full(n, 10.0), np.ones(n))


def test_default_topology() -> None:
    buses = default_topology("pcan", ["PCAN_USBBUS1", "PCAN_USBBUS2", "PCAN_USBBUS3"])
    assert [(b.name, b.bear_ids, b.channel) for b in buses] == [
        ("waist", (1,), "PCAN_USBBUS1"),
        ("left", (2, 3, 4, 5, 6), "PCAN_USBBUS2"),
        ("right", (7, 8, 9, 10, 11), "PCAN_USBBUS3"),
    ]
    with pytest.raises(InvalidInputError, match="missing \\[11\\]"):
        BearBackend([BusConfig("all", tuple(range(1, 11)))], joints=JOINTS)


def test_runs_and_tracks() -> None:
    with _backend() as b:
        assert b.read_state().q.shape == (11,)
        for _ in range(2000):
            b.write_command(_pd(b.n, 0.3))
        s = b.read_state()
        assert s.fresh and s.t == pytest.approx(2.0)
        np.testing.assert_allclose(s.q, 0.3, atol=1e-3)
        assert b.faults() == []


def test_fault_stops_only_its_bus() -> None:
    inj = FaultInjector()
    with _backend(injectors={"left": inj}) as b:
        for _ in range(5):
            b.write_command(_pd(b.n))
        inj.stale.add(4)
        b.write_command(_pd(b.n))
        faults = b.faults()
        assert [(f.code, f.joint) for f in faults] == [(FaultCode.STALE_REPLY, "j4")]
        assert b.bus_status == {
            "waist": BusStatus.RUNNING,
            "left": BusStatus.DAMPING,
            "right": BusStatus.RUNNING,
        }
        assert b.robot.firmware(2).torque_enable is TorqueEnable.DAMPING
        assert b.robot.firmware(7).torque_enable is TorqueEnable.ON
        b.safe_stop("test over")
        assert all(s is BusStatus.DISABLED for s in b.bus_status.values())
        assert all(fw.torque_enable is TorqueEnable.OFF for fw, _ in b.robot.nodes)


def test_bad_command_shape() -> None:
    with _backend() as b, pytest.raises(InvalidInputError, match="11 joints"):
        b.write_command(JointCommand.torque(np.zeros(3)))


def _gains() -> tuple[np.ndarray, np.ndarray]:
    panda = np.array([1, 1, 1, 1, 0, 0, 1, 1, 1, 0, 0], dtype=bool)
    return np.where(panda, 100.0, 10.0), np.where(panda, 5.0, 0.3)


@pytest.mark.slow
def test_dish_length_trajectory_equals_direct_mujoco() -> None:
    """3 s of sinusoidal tracking under gravity: joint trajectories equal within 1e-3 rad.

    The only differences are the frame quantisation (1 urad, 1 mrad/s, 10 mA, gains 0.01 A/rad
    and 1 mA s/rad) of YORI's CAN layout.
    """
    sim = pytest.importorskip("yori.hardware.sim")
    kp, kd = _gains()
    ticks = 3000

    def command(k: int, n: int) -> JointCommand:
        t = k * 0.001
        w = 2 * np.pi * 0.5
        q = 0.2 * np.sin(w * t) * np.ones(n)
        dq = 0.2 * w * np.cos(w * t) * np.ones(n)
        return JointCommand(np.zeros(n), q, dq, kp, kd)

    def run(backend: object) -> np.ndarray:
        out = []
        with backend as b:  # type: ignore[attr-defined]
            for k in range(ticks):
                b.write_command(command(k, b.n))
                out.append(b.read_state().q.copy())
            assert b.faults() == []
        return np.array(out)

    direct = run(sim.MujocoBackend())
    bear = run(BearBackend(emulate=True, plant=sim.MujocoBackend()))
    assert np.ptp(direct, axis=0).max() > 0.3  # the arms really moved
    # A reply carries the state measured before its command acts (as on hardware): the bus
    # path reports one tick later than the direct backend.
    err = np.abs(bear[1:] - direct[:-1]).max()
    assert err < 1e-4, err


def test_nodes_from_description() -> None:
    pytest.importorskip("yori.robot.description")
    nodes = nodes_from_description()
    assert [n.bear_id for n in nodes] == list(range(1, 12))
    wrist = nodes[4]
    assert wrist.current_limit == pytest.approx(10.5 / wrist.torque_constant)
