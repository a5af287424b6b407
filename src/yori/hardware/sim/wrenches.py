"""External pushes on simulated bodies: the wrenches a test or a drill applies, tick by tick."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Wrench", "apply_wrenches", "tick_wrenches"]

FloatArray = NDArray[np.float64]


@dataclass
class Wrench:
    """A world-frame force (N) and torque (N m) on ``body``, at ``site`` when one is named;
    ``ticks_left`` None: until cleared."""

    body: int
    site: int | None
    force: FloatArray
    torque: FloatArray
    ticks_left: int | None


def apply_wrenches(data: Any, wrenches: list[Wrench]) -> None:
    """Write ``wrenches`` into MuJoCo's ``xfrc_applied`` (which acts at each body's centre of
    mass: a force at a site adds its moment about that centre)."""
    data.xfrc_applied[:] = 0.0
    for w in wrenches:
        torque = w.torque
        if w.site is not None:
            torque = torque + np.cross(data.site_xpos[w.site] - data.xipos[w.body], w.force)
        data.xfrc_applied[w.body, :3] += w.force
        data.xfrc_applied[w.body, 3:] += torque


def tick_wrenches(data: Any, wrenches: list[Wrench]) -> list[Wrench]:
    """The wrenches still on after one more tick (a timed one counts down); clears
    ``xfrc_applied`` when none is left."""
    for w in wrenches:
        if w.ticks_left is not None:
            w.ticks_left -= 1
    left = [w for w in wrenches if w.ticks_left is None or w.ticks_left > 0]
    if not left:
        data.xfrc_applied[:] = 0.0
    return left
