"""Geometry of the cell under a belief: :class:`CellGeometry` (frames, the robot's body frame,
tool points, believed poses of tools and objects, grasp and place poses).

Frames: the kitchen layout gives world poses; skills work in the robot's body frame
(``to_body`` converts). A frame's z axis is its approach direction (:mod:`yori.kitchen.frames`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from yori.exceptions import UnknownNameError

if TYPE_CHECKING:
    from yori.kitchen.layout import KitchenLayout
    from yori.world.state import WorldState

__all__ = ["CellGeometry", "tool_rotation"]

FloatArray = NDArray[np.float64]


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


class CellGeometry:
    """Geometry queries over ``layout`` (the kitchen), ``robot`` (kinematics) and ``state``
    (the belief); a base of :class:`yori.skills.context.PlanContext`."""

    layout: KitchenLayout
    state: WorldState

    @property
    def robot(self) -> Any:
        raise NotImplementedError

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
        if name in self.state.inside:
            container, container_T_object = self.state.inside[name]
            return self.pose(container) @ container_T_object
        return self.state.poses[name]

    def tcp(self, arm: str, q: FloatArray | None = None) -> FloatArray:
        """World pose of ``arm``'s tool point at ``q`` (default: the believed configuration)."""
        qq = self.state.q if q is None else q
        return self.world_T_body @ self.robot.fk(qq, f"{arm}_tcp")

    def carried(self, q: FloatArray) -> dict[str, FloatArray]:
        """World poses of what the arms hold (and what rests in it), with the arms at ``q``."""
        out = {}
        for arm, h in self.state.held.items():
            T = self.tcp(arm, q) @ h.tcp_T_object
            out[h.name] = T
            for name in self.state.contents(h.name):
                out[name] = T @ self.state.inside[name][1]
        return out

    def location(self, name: str) -> FloatArray:
        """World pose of a tool/object (believed) or of a kitchen frame."""
        return self.pose(name) if name in self.state.poses else self.frame(name)

    def top(self, name: str) -> float:
        """World height of the top of a tool/object (its believed pose plus its height) or of
        a frame."""
        z = float(self.location(name)[2, 3])
        spec = self.layout.body(name)
        return z + (float(spec.size[2]) if spec is not None else 0.0)

    def centre(self, name: str) -> FloatArray:
        """Believed world position of an object's centre (its bounding box's middle)."""
        spec = self.layout.body(name)
        height = float(spec.size[2]) if spec is not None else 0.0
        return np.asarray((self.pose(name) @ np.array([0.0, 0.0, height / 2, 1.0]))[:3])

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
        believed pose raised by its height, or on top of what already rests in it: the steak
        onto the fries on the plate), e.g. the steak into the pan.
        """
        held = self.state.held.get(arm)
        if held is None:
            from yori.exceptions import InfeasibleError

            raise InfeasibleError(f"the {arm} arm holds nothing to bring to {frame}")
        if frame in self.state.poses:
            T_frame = self.pose(frame).copy()
            T_frame[2, 3] = max(
                [self.top(frame), *(self.top(c) for c in self.state.contents(frame))]
            )
        else:
            T_frame = self.frame(frame)
        yaw = np.arctan2(T_frame[1, 0], T_frame[0, 0])
        T_obj = np.eye(4)
        T_obj[:3, 3] = T_frame[:3, 3] + [0.0, 0.0, lift]
        T_obj[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        return T_obj @ np.linalg.inv(held.tcp_T_object)
