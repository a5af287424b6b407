"""A segment's 1 kHz reference, sampled as the segment reaches it: the rows of sampling it all."""

from __future__ import annotations

import numpy as np

from yori.engine.runtime.runners import SegmentTable
from yori.planning.trajectory import Trajectory

DT = 1e-3
JOINTS = ("a", "b", "c")


def _motion() -> Trajectory:
    t = np.linspace(0.0, 1.234, 9)
    q = np.stack([np.sin(t), np.cos(2.0 * t), t**3], axis=1)
    return Trajectory.from_samples(t, q, JOINTS)


def _hold(seconds: float) -> Trajectory:
    q = np.tile([0.3, -1.2, -0.0], (2, 1))
    zeros = np.zeros((2, 3))
    return Trajectory(np.array([0.0, seconds]), q, zeros, zeros, zeros, JOINTS)


def _bits(a: np.ndarray) -> bytes:
    return np.ascontiguousarray(a).tobytes()


def _rows_match(trajectory: Trajectory, ticks: list[int]) -> None:
    grid = np.arange(0.0, trajectory.duration + DT, DT)
    full = trajectory.sample(grid)
    table = SegmentTable(trajectory, DT)
    for i in ticks:
        j = min(i, grid.size - 1)
        for row, column in zip(table.row(i), full, strict=True):
            assert _bits(row) == _bits(column[j]), (i, row, column[j])


def test_rows_are_those_of_the_whole_grid_bit_for_bit() -> None:
    grid_ticks = round(_motion().duration / DT) + 1
    ticks = list(range(grid_ticks + 5))  # every tick, and past the end
    _rows_match(_motion(), ticks)
    _rows_match(_motion(), [0, 700, 3, 1234, 1240, 250, 249, 999])  # jumps both ways


def test_a_hold_is_constant_and_sampled_once() -> None:
    hold = _hold(900.0)
    assert hold.is_hold and hold.is_constant
    assert _motion().is_hold is False and _motion().is_constant is False
    _rows_match(hold, [0, 1, 250, 40_000, 899_999, 900_000, 900_500])
    calls: list[int] = []
    sample = hold.sample

    class Counting:
        duration = hold.duration
        is_constant = True

        def sample(self, t: np.ndarray) -> tuple[np.ndarray, ...]:
            calls.append(len(t))
            return sample(t)

    table = SegmentTable(Counting(), DT)
    for i in range(0, 900_000, 20):  # a fast-forwarded wait: one tick in 20
        table.row(i)
    assert len(calls) == 1


def test_a_moving_hold_is_not_constant() -> None:
    q = np.tile([0.3, -1.2, 0.0], (2, 1))
    dq = np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 0.1]])
    zeros = np.zeros((2, 3))
    moving = Trajectory(np.array([0.0, 1.0]), q, dq, zeros, zeros, JOINTS)
    assert moving.is_hold and not moving.is_constant
