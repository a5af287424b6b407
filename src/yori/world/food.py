"""Food and containers under a belief: :class:`FoodModel` (where food let go comes to rest, when
it slides out of a tipped container and where it lands, how hard a carrying motion may
accelerate food lying loose on a held plate).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from yori.kitchen.frames import rot_z
from yori.world.geometry import CellGeometry

__all__ = ["CATCH_HEIGHT", "CONTAINERS", "FLAT_CONTAINERS", "GRAVITY", "FoodModel"]

FloatArray = NDArray[np.float64]
CONTAINERS = frozenset({"fry_basket", "induction_pan", "pot", "plate", "tray"})
"""Tool/object types food can rest in (or on): food let go above one goes with it."""
VESSEL_FLOOR = 0.005
"""Height of a vessel's inner floor above its body origin (its bottom), m."""
FLAT_CONTAINERS = frozenset({"plate", "tray", "induction_pan"})
"""Containers food rests *on* (their top face; the pan is a flat disc in the scene) rather than in."""
LIQUID_SPILL_ANGLE = np.radians(55.0)
"""Tilt of a vessel's up axis from vertical past which a notional liquid content (a sauce, a
batter: not a body in the model) pours over its rim."""
SPILL_MARGIN = np.radians(8.0)
"""Tilt past the friction-limited angle at which a lump of food is taken to be sliding out
(it has to accelerate off the wall or the plate it rests on)."""
GRAVITY = 9.81
"""m/s^2."""
LOOSE_GRIP = 0.5
"""Fraction of friction's hold (mu g) that a carrying motion may ask of food lying loose on a
held pan, plate or tray: the rest is margin for the container's tilt and the tracking error."""
CATCH_HEIGHT = 0.5
"""Food let go at most this far (m) above a container's bottom falls into it."""


class FoodModel(CellGeometry):
    """Belief updates and predictions of food in containers (a base of the planning context)."""

    def loose(self) -> dict[str, float]:
        """Food lying loose on a held flat container (pan, plate, tray; a vessel's walls hold
        what is in it), with the largest acceleration (m/s^2) a carrying motion may give it:
        :data:`LOOSE_GRIP` of what friction holds, mu g."""
        return {
            food: LOOSE_GRIP * self._friction(h.name, food) * GRAVITY
            for h in self.state.held.values()
            if self._flat(h.name)
            for food in self.state.contents(h.name)
        }

    def settle(self, name: str, world_T: FloatArray) -> None:
        """Belief update for food let go at ``world_T``: it comes to rest in the container
        below it (on its floor, or on top of a plate or tray -- or on top of food already
        there that it overlaps), or stays where it was let go."""
        self.state = self.state.with_inside(name, None).with_pose(name, world_T)
        spec = self.layout.objects().get(name)
        if spec is None or spec.type != "food":
            return
        for other in self.state.poses:
            found = self._container(other)
            if other == name or found is None:
                continue
            size, floor = found
            T_c = self.pose(other)
            p = np.linalg.solve(T_c, world_T)[:3, 3]
            if (
                abs(p[0]) <= size[0] / 2
                and abs(p[1]) <= size[1] / 2
                and -0.02 <= p[2] <= CATCH_HEIGHT
            ):
                rel = np.asarray(np.linalg.solve(T_c, world_T), dtype=float)
                rel[:3, :3] = rot_z(float(np.arctan2(rel[1, 0], rel[0, 0])))  # lies flat
                rel[2, 3] = self._stack(other, name, rel, floor)
                self.state = self.state.with_inside(name, (other, rel))
                self.state = self.state.with_pose(name, T_c @ rel)
                return

    def relocate(self, name: str, centre: FloatArray) -> None:
        """Belief update from an observation of where an object's centre is (food that slid
        or tumbled where the belief cannot follow: poured, tossed): it moves there, keeping
        its believed orientation and the container it rests in."""
        delta = np.asarray(centre, dtype=float) - self.centre(name)
        if name in self.state.inside:
            container, rel = self.state.inside[name]
            rel = rel.copy()
            rel[:3, 3] += self.pose(container)[:3, :3].T @ delta
            self.state = self.state.with_inside(name, (container, rel))
            self.state = self.state.with_pose(name, self.pose(name))
            return
        T = self.pose(name).copy()
        T[:3, 3] += delta
        self.state = self.state.with_pose(name, T)

    def _stack(self, container: str, name: str, rel: FloatArray, floor: float) -> float:
        """Height in ``container``'s frame that food ``name`` (its pose ``rel`` there) comes to
        rest at: the floor, or the top of the food already in it that it overlaps."""
        spec = self.layout.objects()[name]
        top = floor
        for other in self.state.contents(container):
            o_spec = self.layout.objects().get(other)
            if other == name or o_spec is None:
                continue
            o_rel = self.state.inside[other][1]
            reach = (float(max(spec.size[:2])) + float(max(o_spec.size[:2]))) / 2
            if float(np.linalg.norm(o_rel[:2, 3] - rel[:2, 3])) < reach:
                top = max(top, float(o_rel[2, 3]) + float(o_spec.size[2]))
        return top

    def _container(self, name: str) -> tuple[tuple[float, float, float], float] | None:
        """(size, floor height) of a container tool/object; None for anything else."""
        spec = self.layout.body(name)
        if spec is None or spec.type not in CONTAINERS:
            return None
        size = (float(spec.size[0]), float(spec.size[1]), float(spec.size[2]))
        return size, size[2] if self._flat(name) else VESSEL_FLOOR

    def spill_point(self, container: str, tilted: FloatArray) -> FloatArray:
        """World point of ``container``'s rim that is lowest at world pose ``tilted``: where
        what it holds leaves it when it is tipped."""
        spec = self.layout.body(container)
        if spec is None:
            return np.asarray(tilted[:3, 3], dtype=float)
        sx, sy, sz = (float(v) / f for v, f in zip(spec.size, (2.0, 2.0, 1.0), strict=True))
        rim = np.array([[x, y, sz, 1.0] for x in (-sx, 0.0, sx) for y in (-sy, 0.0, sy)])
        world = (tilted @ rim.T).T[:, :3]
        return np.asarray(world[int(np.argmin(world[:, 2]))], dtype=float)

    def spill_angle(self, container: str, food: str | None = None) -> float:
        """Tilt of ``container``'s up axis from vertical past which ``food`` (default: the
        last of what rests in it to come out) slides out, rad.

        A rigid lump slides once its support is steeper than the friction angle atan(mu), mu
        the larger of the two materials' coefficients (MuJoCo's contact friction): off a flat
        container (plate, tray, pan) at atan(mu); out of a vessel only when the wall it then
        lies against tips past horizontal by that much, 90 deg + atan(mu) (a 55 deg tip of the
        basket leaves the penne lying on its wall). Plus :data:`SPILL_MARGIN`. An empty vessel
        pours its notional liquid at :data:`LIQUID_SPILL_ANGLE`."""
        if food is None:
            foods = self.state.contents(container)
            if not foods:
                return float(LIQUID_SPILL_ANGLE)
            return max(self.spill_angle(container, f) for f in foods)
        flat = self._flat(container)
        return float(
            np.arctan(self._friction(container, food)) + (0.0 if flat else np.pi / 2) + SPILL_MARGIN
        )

    def _flat(self, container: str) -> bool:
        spec = self.layout.body(container)
        return spec is not None and spec.type in FLAT_CONTAINERS

    def _friction(self, container: str, food: str | None) -> float:
        """Contact friction of ``food`` (default: the most sticking of the contents) on
        ``container``: the larger of the two materials' coefficients, as MuJoCo combines them."""
        foods = [food] if food is not None else self.state.contents(container)
        names = [container, *foods]
        specs = [self.layout.body(n) for n in names]
        return max(float(s.material.friction) for s in specs if s is not None)

    def landing(self, container: str, tilted: FloatArray, height: float) -> FloatArray:
        """World point where food sliding out of ``container`` (held at world pose ``tilted``)
        comes down to world height ``height``.

        The food slides down the surface it lies on (the wall of a vessel tipped past
        horizontal, the top of a flat container) with acceleration g (sin b - mu cos b), b that
        surface's slope, over the vessel's depth (the flat container's half width), leaves
        over the lowest rim point (:meth:`spill_point`) with that speed along the surface, and
        falls from there. The lowest rim point when it would not slide."""
        lip = self.spill_point(container, tilted)
        up = np.asarray(tilted[:3, 2], dtype=float)
        across = float(np.linalg.norm(up[:2]))
        spec = self.layout.body(container)
        if spec is None or across < 1e-9:
            return lip
        tilt = float(np.arccos(np.clip(up[2], -1.0, 1.0)))
        flat = self._flat(container)
        slope = tilt if flat else tilt - np.pi / 2
        mu = self._friction(container, None)
        accel = GRAVITY * (np.sin(slope) - mu * np.cos(slope))
        if accel <= 0.0:
            return lip
        run = float(spec.size[0]) / 2 if flat else float(spec.size[2])
        speed = float(np.sqrt(2.0 * accel * run))
        drop = max(0.0, float(lip[2]) - height)
        down = speed * np.sin(slope)
        t = (-down + np.sqrt(down * down + 2.0 * GRAVITY * drop)) / GRAVITY
        out = lip.copy()
        out[:2] += up[:2] / across * speed * np.cos(slope) * t
        out[2] = height
        return out

    def empty_into(self, container: str, target: str, tilted: FloatArray) -> list[str]:
        """Belief update for pouring ``container`` out over ``target`` (a container or a
        frame) with the container at world pose ``tilted`` as the food leaves it: what rests
        in it slides out only if its opening faces down past its :meth:`spill_angle`, lands
        where :meth:`landing` says at the target's top, and rests in whatever container is
        there (the target, if the pour was aimed well). Returns what was poured out."""
        tilt = float(np.arccos(np.clip(tilted[2, 2], -1.0, 1.0)))
        poured = [
            f for f in self.state.contents(container) if tilt > self.spill_angle(container, f)
        ]
        if not poured:
            return []  # not tipped far enough: the food stays in
        T = self.location(target).copy()
        T[:2, 3] = self.landing(container, tilted, self.top(target))[:2]
        T[2, 3] += 0.02
        for name in poured:
            self.settle(name, T)
        return poured
