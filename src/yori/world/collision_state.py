"""Whole-robot state checks for path planning (:mod:`yori.planning.paths`): the robot and what
it carries against the cell, a load against the other arm and its load, and -- unlike the
segment check -- arm against arm and arm against itself or the torso.

:class:`WholeStateChecks` is a base of :class:`~yori.world.collision.CollisionChecker` (it
shares its MuJoCo model and data): :meth:`state_query` prepares the collision filter once per
query, :meth:`valid` and :meth:`state_contacts` then cost one forward kinematics and one
collision pass per state. The segment check's filter is put back after each state.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori.world.contact import ARM_PENETRATION, PENETRATION, Contact
from yori.world.contact import geom_name as _name
from yori.world.contact import pose_from as _pose

__all__ = [
    "ARM_LINK",
    "ARM_OWNER",
    "BETWEEN",
    "SELF_BITS",
    "SELF_PARTNERS",
    "StateQuery",
    "WholeStateChecks",
]

FloatArray = NDArray[np.float64]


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
ARM_OWNER = {"left": 1, "right": 2}
TORSO_OWNER = 3
"""Owner codes of the robot side's geoms (an arm with its load, the torso; 0: the cell)."""
BETWEEN = ("robot", "arms", "left", "right")
"""Which robot-robot pairs :meth:`WholeStateChecks.robot_contacts` reports: all of them, the
two arms (with their loads) against each other, or one arm (with its load) against itself and
the torso."""


class WholeStateChecks:
    """The whole-state queries of the collision checker (module docstring)."""

    # the checker's model, data and geom tables (set by CollisionChecker.__init__)
    model: Any
    data: Any
    _mj: Any
    _body_id: Any
    _geom_body: NDArray[np.int_]
    _robot_geom: NDArray[np.bool_]
    _contype: NDArray[np.int32]
    _conaffinity: NDArray[np.int32]
    _qadr_array: NDArray[np.int_]
    _applied: Any
    _masks: Callable[..., Any]
    """The segment check's per-geom masks (:meth:`CollisionChecker._masks`)."""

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
        one group; :meth:`self_pairs` then drops the few remaining adjacent pairs. Computed
        once (the model's bodies do not change): a goal check prepares a query per motion."""
        memo = getattr(self, "_self_bits_memo", None)
        if memo is not None:
            return memo  # type: ignore[no-any-return]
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
        self._self_bits_memo = (own, partners)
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

    def robot_contacts(self, q: FloatArray, query: StateQuery, between: str) -> list[Contact]:
        """The robot-robot contacts at ``q`` that count (:data:`BETWEEN` says which pairs):
        arm against arm, a load against the other arm or its load, links of one arm that are
        not neighbours against each other and against the torso."""
        if between not in BETWEEN:
            raise ValueError(f"between must be one of {BETWEEN}, got {between!r}")
        if self._collide(q, query) == 0:
            return []
        keep, ours, other, dist = self._counting(query)
        mine, owner = query.mine, query.owner
        a, b = owner[ours], owner[other]
        keep = keep & mine[ours] & mine[other]
        if between == "arms":
            keep &= (a != b) & (a != TORSO_OWNER) & (b != TORSO_OWNER)
        elif between in ARM_OWNER:
            o = ARM_OWNER[between]
            keep &= (
                ((a == o) | (b == o)) & np.isin(a, (o, TORSO_OWNER)) & np.isin(b, (o, TORSO_OWNER))
            )
        m = self.model
        return [
            Contact(_name(m, int(ours[k])), _name(m, int(other[k])), float(-dist[k]))
            for k in np.flatnonzero(keep)
        ]

    def first_robot_contact(
        self, qs: FloatArray, query: StateQuery, between: tuple[str, ...], stride: int = 2
    ) -> tuple[int, Contact] | None:
        """The first sample of a joint path (rows of ``qs``, 11 joints) with a robot-robot
        contact of :meth:`robot_contacts` for any of ``between`` (the deepest there), or None;
        the last row is always checked. A pair of geoms already in contact at the first row is
        not the path's doing (the step that brought them together answers for it) and does
        not count."""
        rows = [*range(0, len(qs), stride)]
        if rows and rows[-1] != len(qs) - 1:
            rows.append(len(qs) - 1)
        start = {
            pair
            for b in between
            for c in self.robot_contacts(qs[0], query, b)
            for pair in ((c.robot_geom, c.other_geom), (c.other_geom, c.robot_geom))
        }
        for i in rows:
            found = [
                c
                for b in between
                for c in self.robot_contacts(qs[i], query, b)
                if (c.robot_geom, c.other_geom) not in start
            ]
            if found:
                return i, max(found, key=lambda c: c.depth)
        return None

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
