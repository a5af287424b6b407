"""The seams between the engine and what it drives: declared capabilities, typed records."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from yori.engine.runtime.log_sink import LogSink
from yori.engine.validation.physics_probe import Recorder
from yori.hardware.backend import JointCommand, JointState, SimulatedCell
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
        every = cell.object_poses(cell.objects)  # one read, each the object's own pose
        each = SimulatedCell.object_poses(cell, cell.objects)
        assert every.shape == (len(cell.objects), 4, 4) and every.tobytes() == each.tobytes()
        assert before.shape == (4, 4) and cell.object_centre(name).shape == (3,)
        cell.throw(name, [0.5, 0.0, 1.5], [0.0, 0.0, 1.0])
        sim.write_command(JointCommand.damping(sim.n, 1.0))  # one physics step
        assert np.allclose(cell.object_pose(name)[:3, 3], [0.5, 0.0, 1.501], atol=2e-3)
        assert not cell.at_rest(1e-3)  # the thrown body moves
    finally:
        sim.close()
    plant = RigidJointPlant(("waist",))
    assert plant.cell() is None


def test_a_state_stamped_anew_is_the_same_state_at_that_time() -> None:
    s = JointState(0.5, np.ones(2), np.zeros(2), np.ones(2), np.full(2, 40.0), fresh=False)
    assert s.at(1.25) == dataclasses.replace(s, t=1.25)
    names = tuple(f.name for f in dataclasses.fields(JointState))
    assert names == ("t", "q", "dq", "tau", "temperature", "fresh")  # what JointState.at copies


def test_the_executor_records_no_motion_for_a_sink_that_keeps_none() -> None:
    from yori.engine.cell import Cell

    class Counting(Recorder):
        def __init__(self, motion: bool) -> None:
            super().__init__()
            self.records_motion, self.calls = motion, 0

        def joint_state(self, state: object) -> bool:
            self.calls += 1
            return False

        def object_pose(self, name: str, t: float, T: object, frame_id: str = "world") -> bool:
            self.calls += 1
            return False

    counts = []
    for motion in (True, False):
        cell = Cell.from_recipe(Path(__file__).resolve().parents[2] / "recipes" / "warmup.yaml")
        sink = Counting(motion)
        sink.backend = backend = _probe(cell, sink)
        result = cell.execute(backend, log=sink)
        backend.shutdown()
        assert result.status == "completed"
        counts.append(sink.calls)
    assert counts[0] > 3000 and counts[1] == 0


def _probe(cell: object, sink: Recorder) -> object:
    from yori.engine.validation.physics_probe import probe_backend

    return probe_backend(cell.scene(), sink)  # type: ignore[attr-defined]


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
