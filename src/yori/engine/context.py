"""What skills see: :class:`PlanContext` (pure planning) and :class:`Runtime` (a running cell).

``WorldState`` is the executor's belief about the cell: where every tool and object is, what
each arm holds (and how: the object's pose in the tool-point frame) and the joint
configuration. The kinematic/dynamic checks advance a predicted ``WorldState`` skill by skill;
the executor re-synchronises it from the simulation (or the hardware) before each skill plans.

Frames: the kitchen layout gives world poses; skills work in the robot's body frame
(``body_T_world`` converts). A frame's z axis is its approach direction (kitchen.frames).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from yori.engine.motion import MotionPlanner, ToolTarget
from yori.exceptions import UnknownNameError

if TYPE_CHECKING:
    from yori.hardware.backend import Backend, JointState
    from yori.kitchen.layout import KitchenLayout
    from yori.skills.base import ControlMode

__all__ = ["Held", "PlanContext", "Runtime", "WorldState", "tool_rotation"]

FloatArray = NDArray[np.float64]
APPROACH_CLEARANCE = 0.10
"""Pre-grasp / retreat distance along the approach direction, m."""
LIFT = 0.06
"""Lift after a grasp and descent before a release, m."""


def tool_rotation(approach: FloatArray) -> FloatArray:
    """Tool-point orientation with z along ``approach`` and x pointing as far down as possible."""
    z = approach / np.linalg.norm(approach)
    down = np.array([0.0, 0.0, -1.0])
    x = down - (down @ z) * z
    if np.linalg.norm(x) < 1e-6:  # approaching vertically: x forward
        fwd = np.array([1.0, 0.0, 0.0])
        x = fwd - (fwd @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


@dataclass
class Held:
    """An object held by an arm: its name and its pose in the arm's tool-point frame."""

    name: str
    tcp_T_object: FloatArray
    mass: float


@dataclass
class WorldState:
    """Belief about the cell (see module docstring). Poses are world 4x4 matrices."""

    q: FloatArray
    poses: dict[str, FloatArray]
    held: dict[str, Held] = field(default_factory=dict)
    tool: dict[str, str] = field(default_factory=dict)
    """Tool mounted on each arm's tool changer (absent = bare flange)."""

    def copy(self) -> WorldState:
        return copy.deepcopy(self)

    def holder_of(self, name: str) -> str | None:
        for arm, held in self.held.items():
            if held.name == name:
                return arm
        return None


@dataclass
class PlanContext:
    """Everything a skill needs to plan (pure: no backend)."""

    planner: MotionPlanner
    layout: KitchenLayout
    state: WorldState
    with_waist: bool = True
    speed: float = 0.5
    collisions: Any = None
    """A :class:`~yori.engine.collision.CollisionChecker` (None: no collision checks)."""

    @property
    def robot(self) -> Any:
        return self.planner.robot

    @property
    def world_T_body(self) -> FloatArray:
        T = np.eye(4)
        p = self.layout.robot
        T[:3, 3] = p.position
        c, s = np.cos(p.yaw), np.sin(p.yaw)
        T[:2, :2] = [[c, -s], [s, c]]
        return T

    def to_body(self, world_T: FloatArray) -> FloatArray:
        return np.asarray(np.linalg.solve(self.world_T_body, world_T), dtype=float)

    def frame(self, name: str) -> FloatArray:
        """World pose of a named kitchen frame (static frames and initial movable ones)."""
        return self.layout.frame(name).matrix()

    def pose(self, name: str) -> FloatArray:
        """Believed world pose of a tool or object (where its holder's tool point has it)."""
        if name not in self.state.poses:
            raise UnknownNameError("object or tool", name, self.state.poses)
        arm = self.state.holder_of(name)
        if arm is not None:
            return self.tcp(arm) @ self.state.held[arm].tcp_T_object
        return self.state.poses[name]

    def tcp(self, arm: str, q: FloatArray | None = None) -> FloatArray:
        """World pose of ``arm``'s tool point at ``q`` (default: the believed configuration)."""
        qq = self.state.q if q is None else q
        return self.world_T_body @ self.robot.fk(qq, f"{arm}_tcp")

    def carried(self, q: FloatArray) -> dict[str, FloatArray]:
        """World poses of what the arms hold, with the arms at ``q``."""
        return {h.name: self.tcp(arm, q) @ h.tcp_T_object for arm, h in self.state.held.items()}

    def location(self, name: str) -> FloatArray:
        """World pose of a tool/object (believed) or of a kitchen frame."""
        return self.pose(name) if name in self.state.poses else self.frame(name)

    def grasp_pose(self, name: str) -> FloatArray:
        """World tool-point pose that grasps ``name`` at its believed pose.

        The layout gives each tool/object a ``<name>.grasp`` frame at its initial pose (z = the
        approach direction); the grasp keeps that frame's pose relative to the body.
        """
        frame = f"{name}.grasp"
        if frame not in self.layout.frames():
            valid = [f.removesuffix(".grasp") for f in self.layout.frames() if f.endswith(".grasp")]
            raise UnknownNameError("object or tool", name, valid)
        T_grasp0 = self.layout.frame(frame).matrix()
        T_body0 = self.layout.body_pose(name)
        T = self.pose(name) @ np.linalg.solve(T_body0, T_grasp0)
        T[:3, :3] = tool_rotation(T[:3, 2])
        return T

    def place_pose(self, arm: str, frame: str, lift: float = 0.0) -> FloatArray:
        """World tool-point pose that puts what ``arm`` holds at ``frame`` (+ ``lift`` up).

        ``frame`` may name a tool or object instead: then the held thing goes on top of it (its
        believed pose raised by its height), e.g. the steak into the pan.
        """
        held = self.state.held.get(arm)
        if held is None:
            from yori.exceptions import InfeasibleError

            raise InfeasibleError(f"the {arm} arm holds nothing to bring to {frame}")
        if frame in self.state.poses:
            T_frame = self.pose(frame).copy()
            spec = self.layout.tools().get(frame) or self.layout.objects().get(frame)
            T_frame[:3, 3] += [0.0, 0.0, float(spec.size[2]) if spec is not None else 0.0]
        else:
            T_frame = self.frame(frame)
        yaw = np.arctan2(T_frame[1, 0], T_frame[0, 0])
        T_obj = np.eye(4)
        T_obj[:3, 3] = T_frame[:3, 3] + [0.0, 0.0, lift]
        T_obj[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        return T_obj @ np.linalg.inv(held.tcp_T_object)

    def target(
        self, world_T_tcp: FloatArray, label: str, full_pose: bool = True, axis_weight: float = 1.0
    ) -> ToolTarget:
        """A planner target (body frame) from a world tool-point pose."""
        T = self.to_body(world_T_tcp)
        rotation = T[:3, :3].copy() if full_pose else None
        return ToolTarget(T[:3, 3].copy(), T[:3, 2].copy(), label, rotation, axis_weight)

    def reach(
        self, arm: str, world_T_tcp: FloatArray, label: str, q_from: FloatArray
    ) -> FloatArray:
        """IK for a world tool-point pose, relaxing orientation only as far as needed.

        Full pose first (6 constraints: needs the waist), then position + tool axis (what a 5-DoF
        arm can honour when the axis lies in its plane), then the position exactly with the tool
        axis turned as close to the requested one as the arm allows (task priority).
        """
        from yori.exceptions import NoSolutionFound

        attempts = [(True, 1.0), (False, 1.0), (False, 0.5)]
        if not self.with_waist:
            attempts = attempts[1:]
        error: NoSolutionFound | None = None
        for full, weight in attempts:
            try:
                target = self.target(world_T_tcp, label, full, weight)
                return self.planner.reach(arm, target, q_from, self.with_waist).q
            except NoSolutionFound as exc:
                error = exc
        if error is None:  # pragma: no cover - attempts is never empty
            raise NoSolutionFound(f"{arm} arm: no IK attempt for {label}")
        raise error


@dataclass
class Runtime:
    """A running cell: the backend, the belief, the per-tick reference and control modes."""

    backend: Backend
    ctx: PlanContext
    state: JointState
    q_ref: FloatArray
    dq_ref: FloatArray
    ddq_ref: FloatArray
    modes: dict[str, ControlMode]
    appliances: Any = None
    events: Callable[..., None] | None = None
    t: float = 0.0
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def sim(self) -> Any:
        """The simulation of the cell: the backend itself (MuJoCo) or the physics behind an
        emulated hardware backend (``backend.plant``); None on real hardware."""
        if hasattr(self.backend, "object_pose"):
            return self.backend
        return getattr(self.backend, "plant", None)

    def emit(self, kind: str, **fields: Any) -> None:
        if self.events is not None:
            self.events(kind, t=self.t, **fields)
