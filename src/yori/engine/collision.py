"""Plan-time collision checking of the robot (and what it carries) against the kitchen.

The checker loads the kitchen scene into its own MuJoCo model (no physics is stepped: only
kinematics and the collision detector), places every tool and object where the belief says,
and reports contacts between the robot's geoms or the bodies it holds on one side and anything
else (modules, parked tools, objects) on the other. The executor's planner checks every stiff
(free-space) segment with it and detours over the top when the direct joint motion would cut
through something; compliant segments are where contact is intended (approach, set down, press)
and are not checked.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require

__all__ = ["CollisionChecker", "Contact"]

FloatArray = NDArray[np.float64]
PENETRATION = 0.003
"""Contacts shallower than this (m) do not count: resting contact and numerical slack."""


@dataclass(frozen=True)
class Contact:
    """A robot (or carried) geom touching something in the cell."""

    robot_geom: str
    other_geom: str
    depth: float


class CollisionChecker:
    """Kinematic collision queries on the kitchen scene (cheap to query, built once)."""

    def __init__(self, scene: Path, joint_names: Iterable[str]) -> None:
        mujoco = require("mujoco")
        self._mj = mujoco
        self.model = mujoco.MjModel.from_xml_path(str(scene))
        self.data = mujoco.MjData(self.model)
        m = self.model
        base = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base")
        self._robot_root = int(m.body_rootid[base])
        self._qadr = [
            int(m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n)])
            for n in joint_names
        ]
        self._free: dict[str, int] = {}
        for j in range(m.njnt):
            if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE:
                self._free[m.body(int(m.jnt_bodyid[j])).name] = int(m.jnt_qposadr[j])
        self._geom_root = m.body_rootid[m.geom_bodyid]
        self._geom_body = m.geom_bodyid
        # which part a robot geom belongs to ('left', 'right', or 'torso' for base/waist)
        self._geom_side = []
        for g in range(m.ngeom):
            body = m.body(int(m.geom_bodyid[g])).name
            side = body.split("_", 1)[0] if body.startswith(("left_", "right_")) else "torso"
            self._geom_side.append(side)
        # robot (2/1) against the cell (1/2) and the movables (3/3); cell-cell pairs are skipped
        # by the broad phase, robot-robot pairs and the holder's own load below
        robot = self._geom_root == self._robot_root
        movable = np.isin(
            self._geom_body,
            [
                int(m.jnt_bodyid[j])
                for j in range(m.njnt)
                if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
            ],
        )
        m.geom_contype[:] = np.where(robot, 2, np.where(movable, 3, 1))
        m.geom_conaffinity[:] = np.where(robot, 1, np.where(movable, 3, 2))

    def place(self, poses: dict[str, FloatArray]) -> None:
        """Put free bodies at world poses (4x4)."""
        from scipy.spatial.transform import Rotation

        for name, T in poses.items():
            adr = self._free.get(name)
            if adr is None:
                continue
            x, y, z, w = Rotation.from_matrix(T[:3, :3]).as_quat()
            self.data.qpos[adr : adr + 3] = T[:3, 3]
            self.data.qpos[adr + 3 : adr + 7] = (w, x, y, z)

    def contacts(
        self,
        q: FloatArray,
        carried: dict[str, FloatArray],
        ignore: Iterable[str] = (),
        parts: Iterable[str] | None = None,
    ) -> list[Contact]:
        """Contacts at joint configuration ``q``; ``carried`` maps held body -> its world pose.

        ``parts`` limits the robot side to those parts ('left', 'right', 'torso'; carried bodies
        always count): a branch of a parallel block answers for its own arm only."""
        mj, m, d = self._mj, self.model, self.data
        for adr, value in zip(self._qadr, q, strict=True):
            d.qpos[adr] = value
        self.place(carried)
        mj.mj_kinematics(m, d)
        mj.mj_collision(m, d)
        held = {mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, n) for n in carried}
        skip = {mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, n) for n in ignore} - {-1}
        out = []
        for c in d.contact[: d.ncon]:
            if c.dist > -PENETRATION:
                continue
            sides = []
            for g in (c.geom1, c.geom2):
                body = int(self._geom_body[g])
                sides.append(self._geom_root[g] == self._robot_root or body in held)
            if sides[0] == sides[1]:  # robot-robot (or held-robot) or cell-cell: not ours
                continue
            other = c.geom2 if sides[0] else c.geom1
            if int(self._geom_body[other]) in skip:
                continue
            mine = c.geom1 if sides[0] else c.geom2
            own_load = int(self._geom_body[mine]) in held
            if parts is not None and not own_load and self._geom_side[mine] not in parts:
                continue
            out.append(Contact(_name(m, mine), _name(m, other), float(-c.dist)))
        return out

    def first_contact(
        self,
        qs: FloatArray,
        carried_at: Any,
        ignore: Iterable[str] = (),
        stride: int = 2,
        parts: Iterable[str] | None = None,
    ) -> tuple[int, Contact] | None:
        """The first sample of a joint path (rows of ``qs``) in contact, or None.

        ``carried_at(q) -> {body: world pose}`` places what the arms hold at each sample.
        """
        ignore = tuple(ignore)
        part_set = None if parts is None else tuple(parts)
        for i in range(0, len(qs), stride):
            found = self.contacts(qs[i], carried_at(qs[i]), ignore, part_set)
            if found:
                return i, max(found, key=lambda c: c.depth)
        return None


def _name(model: Any, geom: int) -> str:
    name = model.geom(geom).name
    return name or f"{model.body(int(model.geom_bodyid[geom])).name}/geom{geom}"
