"""The seams between the engine and what it drives: declared capabilities, typed records."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.runtime.log_sink import LogSink
from yori.engine.validation.physics_probe import Recorder
from yori.hardware.backend import JointCommand, SimulatedCell
from yori.hardware.bear.plant import RigidJointPlant
from yori.skills.base import ActionKind, ControlKind, ControlMode
from yori.world.state import Held, WorldState


def test_run_log_and_recorder_are_log_sinks(tmp_path: Path) -> None:
    from yori.telemetry.writer import RunLog

    log = RunLog(tmp_path / "x.mcap", ("a",))
    assert isinstance(log, LogSink)
    assert isinstance(Recorder(), LogSink)
    assert not isinstance(object(), LogSink)


def test_simulation_declares_a_cell_and_hardware_does_not() -> None:
    from yori.hardware.sim import MujocoBackend, SimOptions
    from yori.kitchen import paths

    sim = MujocoBackend(SimOptions(scene=paths.scene_path()))
    sim.connect()
    try:
        cell = sim.cell()
        assert isinstance(cell, SimulatedCell)
        name = cell.objects[0]
        before = cell.object_pose(name)
        assert before.shape == (4, 4) and cell.object_centre(name).shape == (3,)
        cell.throw(name, [0.5, 0.0, 1.5], [0.0, 0.0, 1.0])
        sim.write_command(JointCommand.damping(sim.n, 1.0))  # one physics step
        assert np.allclose(cell.object_pose(name)[:3, 3], [0.5, 0.0, 1.501], atol=2e-3)
        assert not cell.at_rest(1e-3)  # the thrown body moves
    finally:
        sim.close()
    plant = RigidJointPlant(("waist",))
    assert plant.cell() is None


def test_world_state_is_a_value() -> None:
    q = np.zeros(3)
    s0 = WorldState(q=q, poses={"box": np.eye(4)})
    q[0] = 1.0  # the caller's array is not the state's
    assert s0.q[0] == 0.0
    with pytest.raises(ValueError):
        s0.q[1] = 2.0  # read-only
    with pytest.raises(TypeError):
        s0.poses["box"] = np.eye(4)  # type: ignore[index]
    T = np.eye(4)
    T[:3, 3] = [0.1, 0.2, 0.3]
    s1 = s0.with_pose("box", T).with_held("left", Held("box", np.eye(4), 0.2)).with_q([1, 2, 3])
    assert np.allclose(s0.poses["box"], np.eye(4)) and not s0.held and s0.q[0] == 0.0
    assert np.allclose(s1.poses["box"][:3, 3], [0.1, 0.2, 0.3]) and s1.holder_of("box") == "left"
    assert s1.with_held("left", None).holder_of("box") is None
    s2 = s1.with_inside("salt", ("box", np.eye(4)))
    assert s2.contents("box") == ["salt"] and s1.contents("box") == []


def test_kinds_are_enums_that_read_as_their_names() -> None:
    assert ControlMode.stiff().kind is ControlKind.STIFF
    assert ControlMode.compliant().kind == "compliant"
    assert f"{ActionKind.ATTACH}" == "attach"
