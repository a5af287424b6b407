"""What the physics level judges and how it words it: objects where their step put them
(``P003``), appliances in the state their last command asks for (``P006``), objects a
friction grip let go of (``P007``), and the diagnostics of every finding at its step's
``file:line:col``."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from yori.exceptions import EXIT_INFEASIBLE
from yori.schemas.diagnostics import Diagnostic, Position, Severity

__all__ = [
    "OBJECT_TOLERANCE",
    "Final",
    "ObjectCheck",
    "Region",
    "appliance_problem",
    "check_objects",
    "compliant_at",
    "diag",
    "slip_message",
    "who",
    "xyz",
]

OBJECT_TOLERANCE = 0.05
"""How far (m) an object may end from its target frame."""


@dataclass(frozen=True)
class ObjectCheck:
    """One object expectation of one step: where it should be and where it ended (world, m)."""

    node: Any
    object: str
    target: str
    expected: np.ndarray
    observed: np.ndarray
    region: Region | None = None
    """Food judged by where it rests, not by a point: the container it must be in."""


@dataclass(frozen=True)
class Region:
    """A container's inside at the end of the run: its world pose (bottom centre) and the box
    (half widths, height range, m) in its frame that the food's centre of mass must be in."""

    pose: np.ndarray
    half: tuple[float, float]
    heights: tuple[float, float]
    round: bool = False
    """A disc (plate, pan) of radius ``half[0]`` rather than a box."""

    def outside(self, point: np.ndarray) -> float:
        """How far (m) ``point`` (world) is outside the box; 0 inside it."""
        p = np.linalg.solve(self.pose, np.append(point, 1.0))[:3]
        lo, hi = self.heights
        if self.round:
            across = [max(0.0, float(np.hypot(p[0], p[1])) - self.half[0])]
        else:
            across = [max(0.0, abs(float(p[i])) - self.half[i]) for i in (0, 1)]
        out = [*across, max(0.0, lo - float(p[2]), float(p[2]) - hi)]
        return float(np.linalg.norm(out))


def check_objects(
    checks: Iterable[ObjectCheck], tolerance: float = OBJECT_TOLERANCE
) -> list[Diagnostic]:
    """``P003`` for every object farther than ``tolerance`` from where its step put it, and
    for food whose centre of mass is outside the container it should rest in."""
    out = []
    for c in checks:
        if c.region is not None:
            miss = c.region.outside(c.observed)
            if miss > 0.0:
                out.append(
                    diag(
                        "P003",
                        c.node,
                        f"{c.object} ended {miss * 100:.1f} cm outside {c.target.removeprefix('in ')}: "
                        f"its centre at {xyz(c.observed)}, the container at {xyz(c.region.pose[:3, 3])}",
                    )
                )
            continue
        miss = float(np.linalg.norm(c.observed - c.expected))
        if miss > tolerance:
            out.append(
                diag(
                    "P003",
                    c.node,
                    f"{c.object} ended {miss * 100:.1f} cm from {c.target} (tolerance "
                    f"{tolerance * 100:.0f} cm): at {xyz(c.observed)}, expected {xyz(c.expected)}",
                )
            )
    return out


def appliance_problem(command: str, args: dict[str, Any], status: dict[str, Any]) -> str:
    """Why ``status`` is not what ``command`` asks for ('' when it is)."""
    if status.get("_error"):
        return f"module error 0x{int(status['_error']):02x}"
    if command == "heat" and "setpoint" in args and "setpoint" in status:
        if abs(float(status["setpoint"]) - float(args["setpoint"])) > 1.0:
            return f"setpoint {float(status['setpoint']):.1f} K, commanded {float(args['setpoint']):.1f} K"
        if not status.get("at_temperature") and float(status.get("heater_power", 0.0)) <= 0.0:
            return "not heating (heater off, not at temperature)"
    if command == "off" and float(status.get("heater_power", 0.0)) > 0.0:
        return f"still heating ({float(status['heater_power']):.0f} W)"
    flags = {
        "lower_basket": ("basket_down", True),
        "raise_basket": ("basket_down", False),
        "open_door": ("door_open", True),
        "close_door": ("door_open", False),
    }
    if command in flags and status.get("ready", True):
        key, want = flags[command]
        if key in status and bool(status[key]) != want:
            return f"{key} is {bool(status[key])}, expected {want}"
    return ""


def who(node: Any) -> str:
    arms = "/".join(getattr(node, "arms", ())) or "-"
    return f"step {node.label!r} ({getattr(node, 'skill', 'sequence')}, arm {arms})"


def xyz(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:.3f}" for x in v) + ")"


def diag(
    code: str,
    node: Any,
    message: str,
    exit_code: int = EXIT_INFEASIBLE,
    severity: Severity = Severity.ERROR,
) -> Diagnostic:
    pos = node.pos if isinstance(node.pos, Position) else Position(str(node.pos))
    return Diagnostic(
        code, message, pos, severity=severity, via=tuple(node.via), exit_code=exit_code
    )


@dataclass(frozen=True)
class Final:
    """Body poses at the end of the run (MuJoCo ``xpos``, ``xmat``, ``xipos``)."""

    xpos: np.ndarray
    xmat: np.ndarray
    xipos: np.ndarray

    def pose(self, body: int) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = self.xmat[body]
        T[:3, 3] = self.xpos[body]
        return T


def compliant_at(p: Any, elapsed: float) -> bool:
    """Whether the step planned as ``p`` is in a compliant segment ``elapsed`` s after its start."""
    if p.plan is None:
        return False
    t = 0.0
    for seg in p.plan.segments:
        t += seg.duration
        if elapsed <= t + 1e-9:
            return any(m.kind == "compliant" for m in seg.modes.values())
    return False


def slip_message(slip: Any) -> str:
    """The ``P007`` text of a :class:`yori.hardware.sim.grip.Slip`: the object, both
    coefficients, the squeeze, the load, and what to change."""
    return (
        f"{slip.body} slipped out of the {slip.arm} grip at t={slip.t:.2f} s: "
        f"{slip.load:.2f} N of load in the finger faces, friction holds 2 x mu {slip.true_mu:.3f} "
        f"(true) x {slip.force:.2f} N = {slip.capacity:.2f} N; the grip force was set for mu "
        f"{slip.law_mu:.3f} (used): give the grasp a lower 'friction' (or 'estimate'), a larger "
        "'force' or 'safety_factor'"
    )
