"""The simulated cell's object poses on the run log: each when it moved, or once a second.

:class:`ObjectPoses` keeps, per object, the time and the pose it was last logged at, as arrays
over the cell's objects, so one tick's check of every object is a few array operations on the
poses read in one call (:meth:`~yori.hardware.backend.SimulatedCell.object_poses`) rather than
a 4 x 4 matrix and a comparison per object (the executor checks at 100 Hz, and in every
fast-forward stride). An object is logged when it was never logged, :data:`OBJECT_LOG_KEEP`
seconds after it last was, or once any entry of its pose moved :data:`OBJECT_LOG_MOVE` from
the logged one; a sink that does not take the sample (it returns False) is offered it again
at the next check.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["OBJECT_LOG_KEEP", "OBJECT_LOG_MOVE", "ObjectPoses"]

OBJECT_LOG_MOVE = 1e-3
"""An object's pose is logged again once any entry of it moved this much (m; rotation entries
~0.06 deg) since it was last logged ..."""
OBJECT_LOG_KEEP = 1.0
"""... or this long (s) after: a resting object costs the log one message a second."""


class ObjectPoses:
    """What was last logged of each object of a cell, and the checks against it."""

    def __init__(self) -> None:
        self._names: tuple[str, ...] = ()
        self._seen = np.zeros(0, dtype=bool)
        self._t = np.zeros(0)
        self._pose = np.zeros((0, 4, 4))
        self._order: dict[str, int] = {}
        """Row of each logged object, in the order they were first logged."""

    def log(self, cell: Any, sink: Any, t: float, poses: np.ndarray | None = None) -> np.ndarray:
        """Offer ``sink`` (``object_pose(name, t, T) -> bool``) the pose of each object of
        ``cell`` that is due at ``t`` (module docstring), in the cell's order; ``poses`` are
        the cell's poses when the caller knows them (read earlier, nothing stepped since).
        Returns the poses it used."""
        names = tuple(cell.objects)
        if names != self._names:
            self._reset(names)
        if poses is None:
            poses = np.asarray(cell.object_poses(names), dtype=np.float64)
        moved = np.abs(poses - self._pose).max(axis=(1, 2)) if names else np.zeros(0)
        due = ~self._seen | ~(t - self._t < OBJECT_LOG_KEEP) | ~(moved < OBJECT_LOG_MOVE)
        for i in np.flatnonzero(due):
            pose = poses[i].copy()
            if sink.object_pose(names[i], t, pose):
                self._seen[i], self._t[i], self._pose[i] = True, t, pose
                self._order.setdefault(names[i], int(i))
        return poses

    def resting(self, sink: Any, until: float) -> None:
        """Through a jump over a steady wait: every logged object, at rest, logged once a
        second (:data:`OBJECT_LOG_KEEP`) where it was last logged, up to ``until``."""
        for name, i in self._order.items():
            t, pose = float(self._t[i]), self._pose[i].copy()
            while t + OBJECT_LOG_KEEP <= until:
                t += OBJECT_LOG_KEEP
                sink.object_pose(name, t, pose)
            self._t[i] = t

    def _reset(self, names: tuple[str, ...]) -> None:
        """Start over for a cell with these objects (the first check of a run)."""
        self._names = names
        self._seen = np.zeros(len(names), dtype=bool)
        self._t = np.zeros(len(names))
        self._pose = np.zeros((len(names), 4, 4))
        self._order = {}
