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

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.world.collision_state import StateQuery, WholeStateChecks
from yori.world.contact import (
    ARM_PENETRATION,
    PENETRATION,
    Contact,
)
from yori.world.contact import geom_name as _name

__all__ = ["CollisionChecker", "Contact", "StateQuery"]

FloatArray = NDArray[np.float64]
PART_BITS = {"left": 8, "right": 16, "torso": 32}
"""Collision-filter bit of each robot part (a carried body collides with the others' bits)."""
LOAD_BITS = {"left": 64, "right": 128}
"""Collision-filter bit of what each arm carries (collides with the other arm's load)."""
OWNERS = {"left": 1, "right": 2, "torso": 3}
"""Who a robot-side geom belongs to (its part, or the arm carrying it; 0: the cell)."""


class _Masks(NamedTuple):
    """Per-geom masks of one query (see CollisionChecker._masks)."""

    mine: NDArray[np.bool_]
    skip: NDArray[np.bool_]
    counts: NDArray[np.bool_]
    contype: NDArray[np.int32]
    conaffinity: NDArray[np.int32]
    load: NDArray[np.bool_]
    owner: NDArray[np.int_]


class CollisionChecker(WholeStateChecks):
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
        self._robot_geom = self._geom_root == self._robot_root
        self._qadr_array = np.array(self._qadr, dtype=int)
        self._body_id = {m.body(b).name: b for b in range(m.nbody)}
        self._quat_memo: dict[bytes, FloatArray] = {}
        # which part a robot geom belongs to ('left', 'right', or 'torso' for base/waist)
        self._geom_side = []
        for g in range(m.ngeom):
            body = m.body(int(m.geom_bodyid[g])).name
            side = body.split("_", 1)[0] if body.startswith(("left_", "right_")) else "torso"
            self._geom_side.append(side)
        self._side_array = np.array(self._geom_side)
        self._owner = np.array(
            [
                OWNERS[side] if robot else 0
                for side, robot in zip(self._geom_side, self._robot_geom, strict=True)
            ]
        )
        # collision filter (contype/conaffinity): the robot (2 + its part's bit / 1) against
        # the cell and the movables it does not hold (1/2), and what it holds (2 / the bits of
        # the parts that do not hold it) against those and against the other arm and the torso;
        # so the broad phase skips every pair that cannot count (cell-cell, robot-robot, a load
        # and its own arm, the resting contacts of parked bodies), see _filter
        robot = self._robot_geom
        part = np.array([PART_BITS[side] for side in self._geom_side])
        self._contype = np.where(robot, 2 | part, 1).astype(m.geom_contype.dtype)
        self._conaffinity = np.where(robot, 1, 2).astype(m.geom_conaffinity.dtype)
        self._applied: Any = None
        self._body_filter = (m.body_contype.copy(), m.body_conaffinity.copy())

    def reset(self) -> None:
        """Back to the scene's initial state (every body where the scene file puts it)."""
        self._mj.mj_resetData(self.model, self.data)

    def place(self, poses: dict[str, FloatArray]) -> None:
        """Put free bodies at world poses (4x4)."""
        names = [n for n in poses if n in self._free]
        quats = self._quats([poses[n] for n in names], memo=True)
        for name, quat in zip(names, quats, strict=True):
            adr = self._free[name]
            self.data.qpos[adr : adr + 3] = poses[name][:3, 3]
            self.data.qpos[adr + 3 : adr + 7] = quat

    def _quats(self, poses: list[FloatArray], memo: bool = False) -> list[FloatArray]:
        """MuJoCo (w, x, y, z) quaternions of the rotations of ``poses``; ``memo`` remembers
        them by matrix (the cell's parked bodies are placed again for every motion checked)."""
        if not memo:
            return _quaternions(poses)
        keys = [T[:3, :3].tobytes() for T in poses]
        missing = [i for i, k in enumerate(keys) if k not in self._quat_memo]
        if len(self._quat_memo) + len(missing) > 4096:
            self._quat_memo.clear()
            missing = list(range(len(keys)))
        for i, quat in zip(missing, _quaternions([poses[i] for i in missing]), strict=True):
            self._quat_memo[keys[i]] = quat
        return [self._quat_memo[k] for k in keys]

    def _masks(
        self,
        held: Iterable[str],
        ignore: Iterable[str],
        parts: Iterable[str] | None,
        holders: Mapping[str, str] | None = None,
    ) -> _Masks:
        """Per geom: on the robot's side (robot or carried), to be ignored, counted as ours,
        carried; and the collision filter for this load (``holders``: body -> the arm carrying
        it, so it is checked against the other arm and the torso too)."""
        body = self._geom_body
        held_ids = [self._body_id[n] for n in held if n in self._body_id]
        skip_ids = [self._body_id[n] for n in ignore if n in self._body_id]
        load = np.isin(body, held_ids)
        mine = self._robot_geom | load
        skip = np.isin(body, skip_ids)
        counts = load | (True if parts is None else np.isin(self._side_array, list(parts)))
        contype = np.where(load, 2, self._contype).astype(self._contype.dtype)
        conaffinity = np.where(load, 0, self._conaffinity).astype(self._conaffinity.dtype)
        owner = self._owner.copy()
        for name, arm in (holders or {}).items():
            bid = self._body_id.get(name)
            if bid is not None and arm in LOAD_BITS:
                # against the other arm, the torso and what the other arm holds
                geoms = body == bid
                contype[geoms] = 2 | LOAD_BITS[arm]
                conaffinity[geoms] = sum(
                    bit for side, bit in PART_BITS.items() if side != arm
                ) + sum(bit for side, bit in LOAD_BITS.items() if side != arm)
                owner[geoms] = OWNERS[arm]
        return _Masks(mine, skip, counts, contype, conaffinity, load, owner)

    def _filter(self, masks: _Masks) -> None:
        """Apply ``masks``' collision filter (only pairs with exactly one side the robot or its
        load are generated: the contacts kept below are the same, the others never computed)."""
        if self._applied is not masks:
            self.model.geom_contype[:] = masks.contype
            self.model.geom_conaffinity[:] = masks.conaffinity
            self.model.body_contype[:] = self._body_filter[0]  # as compiled (see _collide)
            self.model.body_conaffinity[:] = self._body_filter[1]
            self._applied = masks

    def _query(
        self,
        q: FloatArray,
        carried: dict[str, FloatArray],
        quats: list[FloatArray],
        masks: _Masks,
    ) -> list[Contact]:
        mj, m, d = self._mj, self.model, self.data
        d.qpos[self._qadr_array] = q
        for (name, T), quat in zip(carried.items(), quats, strict=True):
            adr = self._free.get(name)
            if adr is not None:
                d.qpos[adr : adr + 3] = T[:3, 3]
                d.qpos[adr + 3 : adr + 7] = quat
        self._filter(masks)
        mj.mj_kinematics(m, d)
        mj.mj_collision(m, d)
        if d.ncon == 0:
            return []
        mine, skip, counts = masks.mine, masks.skip, masks.counts
        dist = d.contact.dist
        geom = d.contact.geom
        g1, g2 = geom[:, 0], geom[:, 1]
        load, owner = masks.load, masks.owner
        # a carried body against the other arm, the torso or the other arm's load (the filter
        # made only those robot-side pairs): a load is ours, what it hits the other side
        arms = mine[g1] & mine[g2] & (owner[g1] != owner[g2])
        first_mine = np.where(arms, load[g1], mine[g1])
        ours = np.where(first_mine, g1, g2)
        other = np.where(first_mine, g2, g1)
        # deep enough; one side the robot (or what it holds), the other the cell -- or a load
        # and the other arm; not ignored; and (inside a parallel branch) a part this branch
        # answers for
        sides = (mine[g1] != mine[g2]) | arms
        deep = np.where(arms, dist < -ARM_PENETRATION, dist <= -PENETRATION)
        keep = deep & sides & ~(skip[other] | skip[ours]) & counts[ours]
        return [
            Contact(_name(m, int(ours[k])), _name(m, int(other[k])), float(-dist[k]))
            for k in np.flatnonzero(keep)
        ]

    def contacts(
        self,
        q: FloatArray,
        carried: dict[str, FloatArray],
        ignore: Iterable[str] = (),
        parts: Iterable[str] | None = None,
        holders: Mapping[str, str] | None = None,
    ) -> list[Contact]:
        """Contacts at joint configuration ``q``; ``carried`` maps held body -> its world pose.

        ``parts`` limits the robot side to those parts ('left', 'right', 'torso'; carried bodies
        always count): a branch of a parallel block answers for its own arm only. ``holders``
        (body -> arm) also checks each carried body against the other arm and the torso."""
        masks = self._masks(carried, ignore, parts, holders)
        return self._query(q, carried, self._quats(list(carried.values())), masks)

    def first_contact(
        self,
        qs: FloatArray,
        carried_at: Any,
        ignore: Iterable[str] = (),
        stride: int = 2,
        parts: Iterable[str] | None = None,
        holders: Mapping[str, str] | None = None,
    ) -> tuple[int, Contact] | None:
        """The first sample of a joint path (rows of ``qs``) in contact, or None.

        ``carried_at(q) -> {body: world pose}`` places what the arms hold at each sample.
        """
        rows = range(0, len(qs), stride)
        carried = [carried_at(qs[i]) for i in rows]
        # every carried pose of the path in one quaternion conversion
        flat = self._quats([T for poses in carried for T in poses.values()])
        ignore = tuple(ignore)
        masks: dict[tuple[str, ...], _Masks] = {}
        at = 0
        for i, poses in zip(rows, carried, strict=True):
            held = tuple(poses)
            if held not in masks:
                masks[held] = self._masks(held, ignore, parts, holders)
            quats = flat[at : at + len(held)]
            at += len(held)
            found = self._query(qs[i], poses, quats, masks[held])
            if found:
                return i, max(found, key=lambda c: c.depth)
        return None

    def clearance(
        self,
        q: FloatArray,
        carried: dict[str, FloatArray],
        near: str | tuple[str, ...],
        distmax: float = 0.3,
    ) -> tuple[float, str, str]:
        """The smallest distance (m; negative: the depth of a penetration) between the robot or
        what it carries (``carried``: body -> world pose) and the geoms named ``<near>/...``
        (a module's, or any of several), with the names of the two geoms; ``distmax`` where
        none is closer. Unlike the contact queries it sees a graze too shallow to count."""
        mj, m, d = self._mj, self.model, self.data
        d.qpos[self._qadr_array] = q
        for name, T in carried.items():
            adr = self._free.get(name)
            if adr is not None:
                d.qpos[adr : adr + 3] = T[:3, 3]
                d.qpos[adr + 3 : adr + 7] = _quaternions([T])[0]
        mj.mj_kinematics(m, d)
        held = [self._body_id[n] for n in carried if n in self._body_id]
        ours = np.flatnonzero(self._robot_geom | np.isin(self._geom_body, held))
        prefixes = tuple(f"{n}/" for n in ((near,) if isinstance(near, str) else near))
        theirs = [g for g in range(m.ngeom) if _name(m, g).startswith(prefixes)]
        best = (distmax, "", "")
        fromto = np.zeros(6)
        for a in ours:
            for b in theirs:
                dist = mj.mj_geomDistance(m, d, int(a), int(b), distmax, fromto)
                if dist < best[0]:
                    best = (float(dist), _name(m, int(a)), _name(m, int(b)))
        return best

    # whole-robot state checks (planning): arm-arm and arm-self pairs too ------------------


def _quaternions(poses: list[FloatArray]) -> list[FloatArray]:
    """(w, x, y, z) of each pose's rotation: scipy's, in one call for all of them (the same
    numbers as one call each, at a fraction of the cost)."""
    if not poses:
        return []
    from scipy.spatial.transform import Rotation

    xyzw = Rotation.from_matrix(np.stack([T[:3, :3] for T in poses])).as_quat()
    return [np.array([w, x, y, z]) for x, y, z, w in xyzw]
