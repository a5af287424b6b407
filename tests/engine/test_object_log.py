"""Object poses on the run log: the vectorised check logs what the per-object check did."""

from __future__ import annotations

from typing import Any

import numpy as np

from yori.engine.runtime.object_log import OBJECT_LOG_KEEP, OBJECT_LOG_MOVE, ObjectPoses
from yori.hardware.backend import SimulatedCell


class _Cell:
    """Objects that move now and then (a few by less than the threshold)."""

    def __init__(self, n: int, seed: int) -> None:
        self.objects = tuple(f"obj{i}" for i in range(n))
        self.rng = np.random.default_rng(seed)
        self.poses = np.tile(np.eye(4), (n, 1, 1))

    def step(self) -> None:
        for i in range(len(self.objects)):
            roll = self.rng.random()
            if roll < 0.1:
                self.poses[i, :3, 3] += self.rng.normal(0.0, 5e-3, 3)
            elif roll < 0.3:
                self.poses[i, :3, 3] += self.rng.normal(0.0, 2e-4, 3)

    def object_pose(self, name: str) -> np.ndarray:
        return self.poses[self.objects.index(name)].copy()

    def object_poses(self, names: tuple[str, ...]) -> np.ndarray:
        return SimulatedCell.object_poses(self, names)  # type: ignore[arg-type]


class _Sink:
    """Keeps what it is offered, refusing some samples (a downsampling sink)."""

    def __init__(self, seed: int) -> None:
        self.rng = np.random.default_rng(seed)
        self.kept: list[tuple[str, float, bytes]] = []

    def object_pose(self, name: str, t: float, T: Any) -> bool:
        if self.rng.random() < 0.2:
            return False
        self.kept.append((name, t, np.asarray(T).tobytes()))
        return True


class _Former:
    """The executor's check before :class:`ObjectPoses`: one object at a time."""

    def __init__(self) -> None:
        self.logged: dict[str, tuple[float, np.ndarray]] = {}

    def log(self, cell: _Cell, sink: _Sink, t: float) -> None:
        for name in cell.objects:
            T = np.array(cell.object_pose(name), dtype=np.float64)
            last = self.logged.get(name)
            if (
                last is not None
                and t - last[0] < OBJECT_LOG_KEEP
                and float(np.abs(T - last[1]).max()) < OBJECT_LOG_MOVE
            ):
                continue
            if sink.object_pose(name, t, T):
                self.logged[name] = (t, T)

    def resting(self, sink: _Sink, until: float) -> None:
        for name, (t, T) in list(self.logged.items()):
            while t + OBJECT_LOG_KEEP <= until:
                t += OBJECT_LOG_KEEP
                sink.object_pose(name, t, T)
            self.logged[name] = (t, T)


def test_object_poses_log_what_the_per_object_check_logged() -> None:
    for seed in range(3):
        cells = _Cell(7, seed), _Cell(7, seed)
        sinks = _Sink(seed), _Sink(seed)
        former, poses = _Former(), ObjectPoses()
        t = 0.0
        for k in range(600):
            t = k * 0.01
            for cell in cells:
                cell.step()
            former.log(cells[0], sinks[0], t)
            poses.log(cells[1], sinks[1], t)
            if k % 200 == 199:  # a jump over a steady wait
                former.resting(sinks[0], t + 3.5)
                poses.resting(sinks[1], t + 3.5)
        assert sinks[1].kept == sinks[0].kept
        assert len(sinks[0].kept) > 100


def test_a_cell_without_objects_logs_nothing() -> None:
    cell, sink, poses = _Cell(0, 0), _Sink(0), ObjectPoses()
    poses.log(cell, sink, 0.0)
    poses.resting(sink, 5.0)
    assert sink.kept == []
