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
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from yori._optional import require

__all__ = ["CollisionChecker", "Contact", "StateQuery"]

FloatArray = NDArray[np.float64]
PART_BITS = {"left": 8, "right": 16, "torso": 32}
"""Collision-filter bit of each robot part (a carried body collides with the others' bits)."""
LOAD_BITS = {"left": 64, "right": 128}
"""Collision-filter bit of what each arm carries (collides with the other arm's load)."""
OWNERS = {"left": 1, "right": 2, "torso": 3}
"""Who a robot-side geom belongs to (its part, or the arm carrying it; 0: the cell)."""
PENETRATION = 0.003
ARM_PENETRATION = 0.010
"""Deeper than this (m) a carried load touching the other arm counts: a graze of a few mm (a
basket's wall brushing the idle arm's wrist) shows in the physics as a small tracking error,
a real crossing (a pan swept through the other arm) blocks the motion."""
"""Contacts shallower than this (m) do not count: resting contact and numerical slack."""


@dataclass(frozen=True)
class Contact:
    """A robot (or carried) geom touching something in the cell."""

    robot_geom: str
    other_geom: str
    depth: float


class _Masks(NamedTuple):
    """Per-geom masks of one query (see CollisionChecker._masks)."""

    mine: NDArray[np.bool_]
    skip: NDArray[np.bool_]
    counts: NDArray[np.bool_]
    contype: NDArray[np.int32]
    conaffinity: NDArray[np.int32]
    load: NDArray[np.bool_]
    owner: NDArray[np.int_]


@dataclass(frozen=True)
class StateQuery:
    """A prepared whole-robot state check (see :meth:`CollisionChecker.state_query`): the
    collision filter that also generates robot-robot pairs, which geom pairs count, and how
    each carried body rides on the last link of its arm."""

    contype: NDArray[np.int32]
    conaffinity: NDArray[np.int32]
    mine: NDArray[np.bool_]
    skip: NDArray[np.bool_]
    owner: NDArray[np.int_]
    load: NDArray[np.bool_]
    loads: tuple[tuple[int, int, FloatArray], ...]
    """(load body id, carrying link body id, link_T_body) of each carried body."""


SELF_BITS = {
    "base": 256,
    "waist_link": 512,
    "left_upper": 1024,
    "left_lower": 2048,
    "right_upper": 4096,
    "right_lower": 8192,
}
"""Self-contact groups of the robot's bodies (upper: links 2-3, lower: links 4-6 of an arm)."""
SELF_PARTNERS = {
    "base": ("left_upper", "left_lower", "right_upper", "right_lower"),
    "waist_link": ("left_lower", "right_lower"),
    "left_upper": ("base", "right_upper", "right_lower", "left_lower"),
    "right_upper": ("base", "left_upper", "left_lower", "right_lower"),
    "left_lower": ("base", "waist_link", "left_upper", "right_upper", "right_lower"),
    "right_lower": ("base", "waist_link", "right_upper", "left_upper", "left_lower"),
}
"""Which groups' geoms may touch (symmetric)."""


ARM_LINK = {"left": "left_link6", "right": "right_link6"}
"""The body a carried load rides on (the tool changer's link)."""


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

    # whole-robot state checks (planning): arm-arm and arm-self pairs too ------------------
    def self_pairs(self) -> NDArray[np.bool_]:
        """(ngeom, ngeom) robot geom pairs that count as self contact: different bodies at
        least three joints apart in the tree (adjacent links and the actuator stack of one
        joint group -- the shoulder's yaw, pitch and roll cylinders, which overlap as the
        joints turn -- are left out) that do not touch at the home pose."""
        if getattr(self, "_self_pairs", None) is None:
            mj, m, d = self._mj, self.model, self.data
            robot = self._robot_geom
            body = self._geom_body
            ok = robot[:, None] & robot[None, :] & (body[:, None] != body[None, :])
            up = m.body_parentid[body]
            for near in (up, m.body_parentid[up]):  # parent and grandparent, both ways
                ok &= (near[:, None] != body[None, :]) & (near[None, :] != body[:, None])
            self._apply(np.where(robot, 2, 1), np.where(robot, 3, 2))
            self._applied = None
            keep = d.qpos.copy()
            d.qpos[self._qadr_array] = 0.0
            mj.mj_kinematics(m, d)
            mj.mj_collision(m, d)
            for g1, g2 in d.contact.geom[: d.ncon]:
                ok[g1, g2] = ok[g2, g1] = False
            d.qpos[:] = keep
            self._self_pairs = ok
        return self._self_pairs

    def _self_bits(self) -> tuple[NDArray[np.int_], NDArray[np.int_]]:
        """Per robot geom, its group's self-contact bit and the bits of the groups it may touch:
        the broad phase then never generates the pairs of one joint stack (the waist's shoulder
        actuators against the upper arms, whose cylinders overlap by construction) nor links of
        one group; :meth:`self_pairs` then drops the few remaining adjacent pairs."""
        m = self.model
        names = [m.body(int(b)).name for b in self._geom_body]
        group = []
        for name, robot in zip(names, self._robot_geom, strict=True):
            if not robot:
                group.append("")
            elif name in ("base", "waist_link"):
                group.append(name)
            else:
                side, link = name.split("_link", 1)
                group.append(side + ("_upper" if int(link) <= 3 else "_lower"))
        own = np.array([SELF_BITS.get(g, 0) for g in group])
        partners = np.array([sum(SELF_BITS[p] for p in SELF_PARTNERS.get(g, ())) for g in group])
        return own, partners

    def state_query(
        self,
        q: FloatArray,
        carried: Mapping[str, FloatArray],
        holders: Mapping[str, str],
        ignore: Iterable[str] = (),
    ) -> StateQuery:
        """Prepare :meth:`valid` / :meth:`state_contacts` for one motion.

        ``carried`` (body -> world pose at configuration ``q``) and ``holders`` (body -> arm)
        name what the arms hold: each load rides rigidly on its arm's last link from here on,
        and counts against the cell, the other arm, the torso and the other arm's load. Every
        robot geom also counts against every other robot geom except its own body, its parent
        and child, and the pairs of :meth:`self_pairs`. ``ignore``: bodies left out entirely.
        Free bodies not carried stay where :meth:`place` put them."""
        mj, m, d = self._mj, self.model, self.data
        self.self_pairs()
        masks = self._masks(carried, ignore, None, holders)
        own, partners = self._self_bits()
        contype = np.where(self._robot_geom, self._contype | own, masks.contype)
        conaffinity = np.where(self._robot_geom, 1 | partners, masks.conaffinity)
        skip = masks.skip
        contype = np.where(skip, 0, contype).astype(self._contype.dtype)
        conaffinity = np.where(skip, 0, conaffinity).astype(self._conaffinity.dtype)
        d.qpos[self._qadr_array] = q
        mj.mj_kinematics(m, d)
        loads: list[tuple[int, int, FloatArray]] = []
        for name, T in carried.items():
            arm = holders.get(name)
            if arm not in ARM_LINK or name not in self._body_id:
                continue
            link = self._body_id[ARM_LINK[arm]]
            world_T_link = _pose(d.xpos[link], d.xmat[link])
            link_T_body = np.asarray(np.linalg.solve(world_T_link, T), dtype=float)
            loads.append((self._body_id[name], link, link_T_body))
        return StateQuery(
            contype, conaffinity, masks.mine, skip, masks.owner, masks.load, tuple(loads)
        )

    def state_contacts(self, q: FloatArray, query: StateQuery) -> list[Contact]:
        """Every counting contact at ``q`` (11 joints) under ``query``: robot or load against
        the cell, a load against the other arm / torso / load, and arm-arm / arm-self."""
        if self._collide(q, query) == 0:
            return []
        keep, ours, other, dist = self._counting(query)
        m = self.model
        return [
            Contact(_name(m, int(ours[k])), _name(m, int(other[k])), float(-dist[k]))
            for k in np.flatnonzero(keep)
        ]

    def valid(self, q: FloatArray, query: StateQuery) -> bool:
        """Whether ``q`` is free of every contact :meth:`state_contacts` counts (the fast
        path a sampling planner calls for each state)."""
        return self._collide(q, query) == 0 or not bool(self._counting(query)[0].any())

    def _collide(self, q: FloatArray, query: StateQuery) -> int:
        mj, m, d = self._mj, self.model, self.data
        d.qpos[self._qadr_array] = q
        if self._applied is not query:
            self._apply(query.contype, query.conaffinity)
            self._applied = query
        mj.mj_kinematics(m, d)
        for body, link, link_T_body in query.loads:
            self._carry(body, link, link_T_body)
        mj.mj_collision(m, d)
        return int(d.ncon)

    def _counting(self, query: StateQuery) -> tuple[NDArray[np.bool_], Any, Any, Any]:
        """Which of the last query's contacts count, with each one's robot-side geom, the other
        geom and the signed distance."""
        d = self.data
        geom = d.contact.geom[: d.ncon]
        dist = d.contact.dist[: d.ncon]
        g1, g2 = geom[:, 0], geom[:, 1]
        mine, load, owner = query.mine, query.load, query.owner
        both = mine[g1] & mine[g2]
        load_pair = both & (load[g1] | load[g2]) & (owner[g1] != owner[g2])
        limit = np.where(load_pair, -ARM_PENETRATION, -PENETRATION)
        pair = (mine[g1] != mine[g2]) | self.self_pairs()[g1, g2] | load_pair
        first = np.where(both, load[g1] | ~load[g2], mine[g1])  # a load is ours, else g1
        return (dist < limit) & pair, np.where(first, g1, g2), np.where(first, g2, g1), dist

    def _apply(self, contype: NDArray[np.integer], conaffinity: NDArray[np.integer]) -> None:
        """Set the geoms' collision filter and the bodies' to match: MuJoCo skips a body pair
        by the bodies' masks (the OR of their geoms' masks, as compiled) before it looks at the
        geoms, so robot-robot pairs need them widened (:meth:`_filter` puts them back)."""
        m = self.model
        m.geom_contype[:] = contype
        m.geom_conaffinity[:] = conaffinity
        m.body_contype[:] = 0
        m.body_conaffinity[:] = 0
        np.bitwise_or.at(m.body_contype, self._geom_body, m.geom_contype)
        np.bitwise_or.at(m.body_conaffinity, self._geom_body, m.geom_conaffinity)

    def _carry(self, body: int, link: int, link_T_body: FloatArray) -> None:
        """Move carried ``body`` (and its geoms) to ``link``'s pose times ``link_T_body`` after
        the kinematics (cheaper than a second kinematics pass; collision reads only these)."""
        m, d = self.model, self.data
        R_link = d.xmat[link].reshape(3, 3)
        R = R_link @ link_T_body[:3, :3]
        p = R_link @ link_T_body[:3, 3] + d.xpos[link]
        d.xpos[body] = p
        d.xmat[body] = R.reshape(9)
        adr, num = int(m.body_geomadr[body]), int(m.body_geomnum[body])
        if adr < 0:
            return
        local_R, local_p = self._local_geoms(body, adr, num)
        d.geom_xpos[adr : adr + num] = local_p @ R.T + p
        d.geom_xmat[adr : adr + num] = (R @ local_R).reshape(num, 9)

    def _local_geoms(self, body: int, adr: int, num: int) -> tuple[FloatArray, FloatArray]:
        """Rotations (num, 3, 3) and positions (num, 3) of ``body``'s geoms in its frame."""
        memo: dict[int, tuple[FloatArray, FloatArray]] = self.__dict__.setdefault("_local_memo", {})
        if body not in memo:
            rots = np.zeros((num, 9))
            for k in range(num):
                self._mj.mju_quat2Mat(rots[k], self.model.geom_quat[adr + k])
            pos = np.array(self.model.geom_pos[adr : adr + num], dtype=float)
            memo[body] = (rots.reshape(num, 3, 3), pos)
        return memo[body]


def _pose(p: FloatArray, xmat: FloatArray) -> FloatArray:
    T = np.eye(4)
    T[:3, :3] = np.asarray(xmat).reshape(3, 3)
    T[:3, 3] = p
    return T


def _quaternions(poses: list[FloatArray]) -> list[FloatArray]:
    """(w, x, y, z) of each pose's rotation: scipy's, in one call for all of them (the same
    numbers as one call each, at a fraction of the cost)."""
    if not poses:
        return []
    from scipy.spatial.transform import Rotation

    xyzw = Rotation.from_matrix(np.stack([T[:3, :3] for T in poses])).as_quat()
    return [np.array([w, x, y, z]) for x, y, z, w in xyzw]


def _name(model: Any, geom: int) -> str:
    name = model.geom(geom).name
    return name or f"{model.body(int(model.geom_bodyid[geom])).name}/geom{geom}"
