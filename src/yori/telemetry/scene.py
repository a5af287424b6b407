"""The cell as Foxglove's 3D panel draws it: static scene entities and the frame tree.

Built from the same descriptions the MuJoCo scene is generated from: the robot's kinematic tree
(:func:`yori.robot.tree.build_tree`, whose links are the URDF's links and whose primitives are
the MJCF's geoms) and the kitchen layout's module, tool and object primitives
(:func:`yori.kitchen.geometry.module_prims` / ``body_prims``, as in :mod:`yori.kitchen.mjcf`).

Frames: ``world`` (the kitchen's), ``base`` (the robot's body frame, at ``robot.position``)
and every URDF link below it, one frame per tool and object (its bottom centre, as logged on
``/objects/<name>/pose``). Module entities are drawn in ``world``; a robot link's primitives in
its link frame, a body's in its own frame, so the transforms on ``/tf`` move them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.telemetry.messages import quaternion_from_matrix

__all__ = ["CellScene", "Entity", "FrameTree", "LinkFrame", "cell_scene", "scene_update"]

Quat = tuple[float, float, float, float]
Vec = tuple[float, float, float]

_MODULE_RGBA = {
    "cabinet": (0.86, 0.87, 0.88, 1.0),
    "steel": (0.62, 0.64, 0.66, 1.0),
    "panel": (0.25, 0.26, 0.28, 1.0),
    "glass": (0.08, 0.08, 0.10, 0.9),
    "oil": (0.85, 0.62, 0.15, 0.6),
    "water": (0.35, 0.55, 0.9, 0.5),
}
_BODY_RGBA = (0.72, 0.56, 0.38, 1.0)
_TOOL_RGBA = (0.55, 0.57, 0.6, 1.0)


@dataclass(frozen=True)
class LinkFrame:
    """One URDF link: ``parent_T_link(q) = origin @ rot(axis, q[joint])`` (joint -1: fixed)."""

    name: str
    parent: str
    translation: Vec
    rotation: Quat
    joint: int
    axis: Vec


@dataclass(frozen=True)
class Entity:
    """One scene entity: its frame, id and primitives (``foxglove.messages`` values)."""

    frame_id: str
    id: str
    cubes: tuple[Any, ...]
    cylinders: tuple[Any, ...]


@dataclass(frozen=True)
class CellScene:
    """What a run log needs to draw the cell: the links, the base pose, the static entities."""

    links: tuple[LinkFrame, ...]
    base_translation: Vec
    base_rotation: Quat
    entities: tuple[Entity, ...]
    """Modules, tools, objects and robot links."""
    bodies: tuple[str, ...]
    """Tools and objects: each has a frame of its own, moved by its logged pose."""
    body_poses: tuple[tuple[float, ...], ...]
    """Each body's initial pose in ``world`` (x, y, z, qx, qy, qz, qw), until one is logged."""

    @property
    def frame_ids(self) -> tuple[str, ...]:
        return ("world", "base", *(link.name for link in self.links), *self.bodies)


class FrameTree:
    """The transforms of ``/tf``: ``base`` in ``world``, every link in its parent (from the
    joint positions), every tool and object in ``world`` (from its latest logged pose)."""

    def __init__(self, scene: CellScene) -> None:
        links = scene.links
        self.pairs = (
            ("world", "base"),
            *((link.parent, link.name) for link in links),
            *(("world", b) for b in scene.bodies),
        )
        self._n_links = len(links)
        self._joint = np.array([max(link.joint, 0) for link in links], dtype=np.intp)
        moving = np.array([link.joint >= 0 for link in links], dtype=float)
        self._axis = np.array([link.axis for link in links], dtype=float) * moving[:, None]
        self._moving = moving
        self._origin = np.array([(*link.translation, *link.rotation) for link in links])
        self.values = np.zeros((len(self.pairs), 7))
        """(n_pairs, 7): translation x, y, z and rotation x, y, z, w of every pair."""
        self.values[:, 6] = 1.0
        self.values[0] = (*scene.base_translation, *scene.base_rotation)
        self.values[1 : 1 + len(links), :3] = self._origin[:, :3]
        self._body = {b: 1 + len(links) + i for i, b in enumerate(scene.bodies)}
        self._body_at = {b: scene.body_poses[i] for i, b in enumerate(scene.bodies)}
        for b, pose in self._body_at.items():
            self.values[self._body[b]] = pose

    def set_joints(self, q: NDArray[np.float64]) -> None:
        """Link rotations at ``q``: origin rotation times the joint's turn about its axis."""
        half = 0.5 * np.asarray(q, dtype=float)[self._joint] * self._moving
        s = np.sin(half)
        turn = np.column_stack([self._axis * s[:, None], np.cos(half)])
        self.values[1 : 1 + self._n_links, 3:] = _quat_mul(self._origin[:, 3:], turn)

    def set_body(self, name: str, pose: tuple[float, ...]) -> bool:
        """A tool's or object's pose in ``world`` (x, y, z, qx, qy, qz, qw); False if unknown."""
        row = self._body.get(name)
        if row is None:
            return False
        self.values[row] = pose
        return True


def _quat_mul(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """Row-wise Hamilton products of (n, 4) quaternions stored x, y, z, w."""
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.column_stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def _vec(p: Any) -> Vec:
    return (float(p[0]), float(p[1]), float(p[2]))


def _links(description: Any) -> tuple[LinkFrame, ...]:
    """Every URDF link but ``base``, parents first (as :mod:`yori.robot.model_writers`)."""
    from yori.robot.tree import build_tree

    names = description.joint_names
    out = []
    for node in build_tree(description):
        if node.parent is not None:
            out.append(
                LinkFrame(
                    name=node.name,
                    parent=node.parent,
                    translation=_vec(node.origin[:3, 3]),
                    rotation=quaternion_from_matrix(node.origin[:3, :3]),
                    joint=names.index(node.joint) if node.joint in names else -1,
                    axis=_vec(node.axis),
                )
            )
        for site, pos in node.sites:  # the URDF's fixed links (ee, tcp)
            out.append(LinkFrame(site, node.name, _vec(pos), (0.0, 0.0, 0.0, 1.0), -1, (0, 0, 1)))
    return tuple(out)


def cell_scene(layout: Any, description: Any) -> CellScene:
    """The scene of ``layout`` (a :class:`~yori.kitchen.layout.KitchenLayout`) with the robot
    of ``description`` (a :class:`~yori.robot.description.RobotDescription`)."""
    from yori.kitchen.geometry import body_prims, module_prims
    from yori.robot.tree import build_tree

    fx = _foxglove()
    entities = [_entity(fx, "world", "floor", [_floor(fx)], [])]
    for m in layout.module_specs:
        M = layout.module_pose(m.name)
        cubes, cylinders = _prims(fx, module_prims(m), M, _MODULE_RGBA)
        entities.append(_entity(fx, "world", f"module/{m.name}", cubes, cylinders))
    bodies = [*layout.tool_specs, *layout.object_specs]
    tools = {b.name for b in layout.tool_specs}
    for body in bodies:
        T = layout.body_pose(body.name)
        approach = T[:3, :3].T @ layout.frame(f"{body.name}.grasp").approach
        rgba = _TOOL_RGBA if body.name in tools else _BODY_RGBA
        cubes, cylinders = _prims(fx, body_prims(body, approach), np.eye(4), {}, rgba)
        kind = "tool" if body.name in tools else "object"
        entities.append(_entity(fx, body.name, f"{kind}/{body.name}", cubes, cylinders))
    for node in build_tree(description):
        cubes, cylinders = _robot_prims(fx, node.geoms)
        if cubes or cylinders:
            entities.append(_entity(fx, node.name, f"robot/{node.name}", cubes, cylinders))
    yaw = float(layout.robot.yaw)
    return CellScene(
        links=_links(description),
        base_translation=_vec(layout.robot.position),
        base_rotation=(0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)),
        entities=tuple(entities),
        bodies=tuple(b.name for b in bodies),
        body_poses=tuple(_pose7(layout.body_pose(b.name)) for b in bodies),
    )


def _pose7(T: NDArray[np.float64]) -> tuple[float, ...]:
    return (*_vec(T[:3, 3]), *quaternion_from_matrix(T[:3, :3]))


def scene_update(scene: CellScene, ns: int) -> bytes:
    """The static scene as one ``foxglove.SceneUpdate`` (protobuf), every entity stamped ``ns``."""
    fx = _foxglove()
    sec, nsec = divmod(int(ns), 1_000_000_000)
    stamp = fx.Timestamp(sec=sec, nsec=nsec)
    entities = [
        fx.SceneEntity(
            timestamp=stamp,
            frame_id=e.frame_id,
            id=e.id,
            frame_locked=True,
            cubes=list(e.cubes),
            cylinders=list(e.cylinders),
        )
        for e in scene.entities
    ]
    data: bytes = fx.SceneUpdate(entities=entities).encode()
    return data


def _foxglove() -> Any:
    from yori._optional import require

    return require("foxglove.messages")


def _entity(fx: Any, frame: str, eid: str, cubes: list[Any], cylinders: list[Any]) -> Entity:
    return Entity(frame, eid, tuple(cubes), tuple(cylinders))


def _pose(fx: Any, T: NDArray[np.float64]) -> Any:
    x, y, z, w = quaternion_from_matrix(T[:3, :3])
    p = T[:3, 3]
    return fx.Pose(
        position=fx.Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
        orientation=fx.Quaternion(x=x, y=y, z=z, w=w),
    )


def _color(fx: Any, rgba: tuple[float, ...]) -> Any:
    return fx.Color(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3])


def _floor(fx: Any) -> Any:
    T = np.eye(4)
    T[2, 3] = -0.005
    return fx.CubePrimitive(
        pose=_pose(fx, T),
        size=fx.Vector3(x=4.0, y=4.0, z=0.01),
        color=_color(fx, (0.5,) * 3 + (1,)),
    )


def _segment(a: NDArray[np.float64], b: NDArray[np.float64]) -> NDArray[np.float64]:
    """The pose of a cylinder from ``a`` to ``b``: centre between them, z along the segment."""
    z = b - a
    z = z / max(float(np.linalg.norm(z)), 1e-12)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.column_stack([x, np.cross(z, x), z])
    T[:3, 3] = (a + b) / 2
    return T


def _shape(
    fx: Any,
    kind: str,
    size: tuple[float, ...],
    fromto: tuple[float, ...] | None,
    T: NDArray[np.float64],
    rgba: tuple[float, ...],
    cubes: list[Any],
    cylinders: list[Any],
) -> None:
    """One MuJoCo-style primitive (box half extents; cylinder/capsule radius + half height or
    ``fromto``) at ``T`` as Foxglove cubes and cylinders (a capsule's end caps as short ones)."""
    color = _color(fx, rgba)
    if kind == "box":
        full = fx.Vector3(x=2 * size[0], y=2 * size[1], z=2 * size[2])
        cubes.append(fx.CubePrimitive(pose=_pose(fx, T), size=full, color=color))
        return
    r = size[0]
    if fromto is not None:
        R, o = T[:3, :3], T[:3, 3]
        a, b = R @ np.asarray(fromto[:3]) + o, R @ np.asarray(fromto[3:]) + o
        P, length = _segment(a, b), float(np.linalg.norm(b - a))
    else:
        P, length = T, 2 * size[1]
    if kind == "capsule":
        length += 2 * r
    full = fx.Vector3(x=2 * r, y=2 * r, z=length)
    cylinders.append(
        fx.CylinderPrimitive(pose=_pose(fx, P), size=full, bottom_scale=1, top_scale=1, color=color)
    )


def _prims(
    fx: Any,
    prims: list[Any],
    M: NDArray[np.float64],
    palette: Mapping[str, tuple[float, ...]],
    rgba: tuple[float, ...] = (0.8, 0.8, 0.8, 1.0),
) -> tuple[list[Any], list[Any]]:
    cubes: list[Any] = []
    cylinders: list[Any] = []
    for p in prims:
        T = M.copy()
        T[:3, 3] = M[:3, :3] @ np.asarray(p.pos) + M[:3, 3]
        color = palette.get(p.material, rgba)
        _shape(fx, p.type, p.size, p.fromto, T if p.fromto is None else M, color, cubes, cylinders)
    return cubes, cylinders


def _robot_prims(fx: Any, geoms: tuple[Any, ...]) -> tuple[list[Any], list[Any]]:
    cubes: list[Any] = []
    cylinders: list[Any] = []
    for g in geoms:
        T = np.eye(4)
        if g.pos is not None:
            T[:3, 3] = g.pos
        rgba = tuple(float(v) for v in g.rgba.split())
        _shape(fx, g.type, g.size, g.fromto, T, rgba, cubes, cylinders)
    return cubes, cylinders
