"""The run-time conditions of a catch (``receive``): the box within
:data:`CAPTURE_DISTANCE` of the tool point ends the catch segment, a box never that close fails
it, and a latched box that drifts more than :data:`DROP_DISTANCE` in the gripper fails the hold."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import HardwareError
from yori.skills.context import Runtime

__all__ = ["CAPTURE_DISTANCE", "DROP_DISTANCE"]

FloatArray = NDArray[np.float64]
CAPTURE_DISTANCE = 0.05
"""The latch closes when the box centre is this close to the tool point, m."""
DROP_DISTANCE = 0.05
"""At the end of ``hold`` the box centre must be within this of where it was latched, m."""


def _pose(rt: Runtime, name: str) -> FloatArray:
    cell = rt.cell  # the simulated cell (object poses); the throw refuses to run without one
    if cell is None:
        raise HardwareError("receive needs the simulated box: no perception on hardware yet")
    return np.asarray(cell.object_pose(name), dtype=np.float64)


def _box_centre(rt: Runtime, name: str, box_half: float) -> FloatArray:
    T = _pose(rt, name)
    return np.asarray(T[:3, 3] + T[:3, 2] * box_half, dtype=float)


def _conditions(arm: str, name: str, box_half: float) -> tuple[Any, Any, Any]:
    """``until``/``check`` closures of the catch and hold segments."""
    latched: dict[str, FloatArray] = {}

    def gap(rt: Runtime) -> float:
        tcp = rt.ctx.tcp(arm, rt.state.q)[:3, 3]
        return float(np.linalg.norm(_box_centre(rt, name, box_half) - tcp))

    def near(rt: Runtime) -> bool:
        d = gap(rt)
        rt.catch_closest[name] = min(rt.catch_closest.get(name, np.inf), d)
        if d < CAPTURE_DISTANCE:
            tcp = rt.ctx.tcp(arm, rt.state.q)
            latched["tcp_box"] = np.asarray(np.linalg.solve(tcp, _pose(rt, name)), dtype=np.float64)
            return True
        return False

    def missed(rt: Runtime) -> str | None:
        if "tcp_box" in latched:
            return None
        closest = rt.catch_closest.get(name, np.inf)
        return f"{name} was not caught (closest {closest:.3f} m, capture {CAPTURE_DISTANCE} m)"

    def still_held(rt: Runtime) -> str | None:
        cell = rt.cell
        if cell is not None and cell.held(arm) != name:
            return f"{name} is no longer latched by the {arm} arm"
        tcp_box = np.linalg.solve(rt.ctx.tcp(arm, rt.state.q), _pose(rt, name))
        drift = float(np.linalg.norm(tcp_box[:3, 3] - latched["tcp_box"][:3, 3]))
        if drift > DROP_DISTANCE:
            return f"{name} slipped {drift:.3f} m in the {arm} gripper"
        rt.caught.append(name)
        return None

    return near, missed, still_held
