"""Food and containers as pure functions over a :class:`~yori.world.state.WorldState`: where
food let go comes to rest (:func:`settle`), when it slides out of a tipped container
(:func:`spill_angle`) and where it lands (:func:`landing`, :func:`empty_into`), how hard a
carrying motion may accelerate food lying loose on a held plate (:func:`loose`).

Each function takes the world it judges and returns values or a new world; none keeps or
changes state. The ones that need where held things are (:func:`settle`, :func:`relocate`,
:func:`empty_into`) take a ``cell`` for the layout and the robot's kinematics: the geometry is
evaluated at the world passed in, never at the cell's own. :class:`FoodModel` applies them to
the planning context's belief.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from yori.kitchen.frames import rot_z
from yori.world.geometry import CellGeometry

if TYPE_CHECKING:
    from yori.kitchen.layout import KitchenLayout
    from yori.world.state import WorldState

__all__ = [
    "CATCH_HEIGHT",
    "CONTAINERS",
    "FLAT_CONTAINERS",
    "GRAVITY",
    "Emptied",
    "FoodModel",
    "empty_into",
    "geometry_at",
    "landing",
    "loose",
    "relocate",
    "settle",
    "spill_angle",
    "spill_point",
]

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


@dataclass(frozen=True, eq=False)
class _At(CellGeometry):
    """The cell's geometry at one world (read-only: the world is a value)."""

    layout: KitchenLayout
    model: Any
    state: WorldState

    @property
    def robot(self) -> Any:
        return self.model


def geometry_at(cell: CellGeometry, world: WorldState) -> CellGeometry:
    """``cell``'s geometry (layout and kinematics) evaluated at ``world``."""
    return _At(cell.layout, cell.robot, world)


@dataclass(frozen=True, eq=False)
class Emptied:
    """What :func:`empty_into` predicts: the world after the pour and what slid out."""

    world: WorldState
    poured: tuple[str, ...]


# -- friction and spilling (layout and world only) -----------------------------------------
def _flat(layout: KitchenLayout, container: str) -> bool:
    spec = layout.body(container)
    return spec is not None and spec.type in FLAT_CONTAINERS


def _friction(layout: KitchenLayout, world: WorldState, container: str, food: str | None) -> float:
    """Contact friction of ``food`` (default: the most sticking of the contents) on
    ``container``: the larger of the two materials' coefficients, as MuJoCo combines them."""
    foods = [food] if food is not None else world.contents(container)
    names = [container, *foods]
    specs = [layout.body(n) for n in names]
    return max(float(s.material.friction) for s in specs if s is not None)


def loose(layout: KitchenLayout, world: WorldState) -> dict[str, float]:
    """Food lying loose on a held flat container (pan, plate, tray; a vessel's walls hold what
    is in it), with the largest acceleration (m/s^2) a carrying motion may give it:
    :data:`LOOSE_GRIP` of what friction holds, mu g."""
    return {
        food: LOOSE_GRIP * _friction(layout, world, h.name, food) * GRAVITY
        for h in world.held.values()
        if _flat(layout, h.name)
        for food in world.contents(h.name)
    }


def spill_point(layout: KitchenLayout, container: str, tilted: FloatArray) -> FloatArray:
    """World point of ``container``'s rim that is lowest at world pose ``tilted``: where what
    it holds leaves it when it is tipped."""
    spec = layout.body(container)
    if spec is None:
        return np.asarray(tilted[:3, 3], dtype=float)
    sx, sy, sz = (float(v) / f for v, f in zip(spec.size, (2.0, 2.0, 1.0), strict=True))
    rim = np.array([[x, y, sz, 1.0] for x in (-sx, 0.0, sx) for y in (-sy, 0.0, sy)])
    at = (tilted @ rim.T).T[:, :3]
    return np.asarray(at[int(np.argmin(at[:, 2]))], dtype=float)


def spill_angle(
    layout: KitchenLayout, world: WorldState, container: str, food: str | None = None
) -> float:
    """Tilt of ``container``'s up axis from vertical past which ``food`` (default: the last of
    what rests in it in ``world`` to come out) slides out, rad.

    A rigid lump slides once its support is steeper than the friction angle atan(mu), mu the
    larger of the two materials' coefficients (MuJoCo's contact friction): off a flat
    container (plate, tray, pan) at atan(mu); out of a vessel only when the wall it then lies
    against tips past horizontal by that much, 90 deg + atan(mu) (a 55 deg tip of the basket
    leaves the penne lying on its wall). Plus :data:`SPILL_MARGIN`. An empty vessel pours its
    notional liquid at :data:`LIQUID_SPILL_ANGLE`."""
    if food is None:
        foods = world.contents(container)
        if not foods:
            return float(LIQUID_SPILL_ANGLE)
        return max(spill_angle(layout, world, container, f) for f in foods)
    flat = _flat(layout, container)
    return float(
        np.arctan(_friction(layout, world, container, food))
        + (0.0 if flat else np.pi / 2)
        + SPILL_MARGIN
    )


def landing(
    layout: KitchenLayout, world: WorldState, container: str, tilted: FloatArray, height: float
) -> FloatArray:
    """World point where food sliding out of ``container`` (held at world pose ``tilted``)
    comes down to world height ``height``.

    The food slides down the surface it lies on (the wall of a vessel tipped past horizontal,
    the top of a flat container) with acceleration g (sin b - mu cos b), b that surface's
    slope, over the vessel's depth (the flat container's half width), leaves over the lowest
    rim point (:func:`spill_point`) with that speed along the surface, and falls from there.
    The lowest rim point when it would not slide."""
    lip = spill_point(layout, container, tilted)
    up = np.asarray(tilted[:3, 2], dtype=float)
    across = float(np.linalg.norm(up[:2]))
    spec = layout.body(container)
    if spec is None or across < 1e-9:
        return lip
    tilt = float(np.arccos(np.clip(up[2], -1.0, 1.0)))
    flat = _flat(layout, container)
    slope = tilt if flat else tilt - np.pi / 2
    mu = _friction(layout, world, container, None)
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


# -- where food comes to rest (needs where held containers are) ------------------------------
def _container(layout: KitchenLayout, name: str) -> tuple[tuple[float, float, float], float] | None:
    """(size, floor height) of a container tool/object; None for anything else."""
    spec = layout.body(name)
    if spec is None or spec.type not in CONTAINERS:
        return None
    size = (float(spec.size[0]), float(spec.size[1]), float(spec.size[2]))
    return size, size[2] if _flat(layout, name) else VESSEL_FLOOR


def _stack(
    layout: KitchenLayout,
    world: WorldState,
    container: str,
    name: str,
    rel: FloatArray,
    floor: float,
) -> float:
    """Height in ``container``'s frame that food ``name`` (its pose ``rel`` there) comes to rest
    at: the floor, or the top of the food already in it that it overlaps."""
    spec = layout.objects()[name]
    top = floor
    for other in world.contents(container):
        o_spec = layout.objects().get(other)
        if other == name or o_spec is None:
            continue
        o_rel = world.inside[other][1]
        reach = (float(max(spec.size[:2])) + float(max(o_spec.size[:2]))) / 2
        if float(np.linalg.norm(o_rel[:2, 3] - rel[:2, 3])) < reach:
            top = max(top, float(o_rel[2, 3]) + float(o_spec.size[2]))
    return top


def settle(cell: CellGeometry, world: WorldState, name: str, world_T: FloatArray) -> WorldState:
    """The world after food ``name`` is let go at ``world_T``: it comes to rest in the container
    below it (on its floor, or on top of a plate or tray -- or on top of food already there
    that it overlaps), or stays where it was let go. Anything but food just rests there."""
    world = world.with_inside(name, None).with_pose(name, world_T)
    layout = cell.layout
    spec = layout.objects().get(name)
    if spec is None or spec.type != "food":
        return world
    at = geometry_at(cell, world)
    for other in world.poses:
        found = _container(layout, other)
        if other == name or found is None:
            continue
        size, floor = found
        T_c = at.pose(other)
        p = np.linalg.solve(T_c, world_T)[:3, 3]
        if abs(p[0]) <= size[0] / 2 and abs(p[1]) <= size[1] / 2 and -0.02 <= p[2] <= CATCH_HEIGHT:
            rel = np.asarray(np.linalg.solve(T_c, world_T), dtype=float)
            rel[:3, :3] = rot_z(float(np.arctan2(rel[1, 0], rel[0, 0])))  # lies flat
            rel[2, 3] = _stack(layout, world, other, name, rel, floor)
            return world.with_inside(name, (other, rel)).with_pose(name, T_c @ rel)
    return world


def relocate(cell: CellGeometry, world: WorldState, name: str, centre: FloatArray) -> WorldState:
    """The world after an observation of where an object's centre is (food that slid or
    tumbled where the belief cannot follow: poured, tossed): it is there, keeping its believed
    orientation and the container it rests in."""
    at = geometry_at(cell, world)
    delta = np.asarray(centre, dtype=float) - at.centre(name)
    if name in world.inside:
        container, rel = world.inside[name]
        rel = rel.copy()
        rel[:3, 3] += at.pose(container)[:3, :3].T @ delta
        world = world.with_inside(name, (container, rel))
        return world.with_pose(name, geometry_at(cell, world).pose(name))
    T = at.pose(name).copy()
    T[:3, 3] += delta
    return world.with_pose(name, T)


def empty_into(
    cell: CellGeometry, world: WorldState, container: str, target: str, tilted: FloatArray
) -> Emptied:
    """Pouring ``container`` out over ``target`` (a container or a frame) with the container at
    world pose ``tilted`` as the food leaves it: what rests in it slides out only if its
    opening faces down past its :func:`spill_angle`, lands where :func:`landing` says at the
    target's top, and rests in whatever container is there (the target, if the pour was aimed
    well). The world after it, and what was poured out (nothing: ``world`` itself)."""
    layout = cell.layout
    tilt = float(np.arccos(np.clip(tilted[2, 2], -1.0, 1.0)))
    poured = tuple(
        f for f in world.contents(container) if tilt > spill_angle(layout, world, container, f)
    )
    if not poured:
        return Emptied(world, ())  # not tipped far enough: the food stays in
    at = geometry_at(cell, world)
    T = at.location(target).copy()
    T[:2, 3] = landing(layout, world, container, tilted, at.top(target))[:2]
    T[2, 3] += 0.02
    for name in poured:
        world = settle(cell, world, name, T)
    return Emptied(world, poured)


class FoodModel(CellGeometry):
    """The food model applied to the planning context's belief (a base of
    :class:`yori.skills.context.PlanContext`): each update replaces ``state`` with the world
    the pure function returns; each query reads it."""

    def loose(self) -> dict[str, float]:
        """:func:`loose` of the current belief."""
        return loose(self.layout, self.state)

    def settle(self, name: str, world_T: FloatArray) -> None:
        """The belief after food ``name`` is let go at ``world_T`` (:func:`settle`)."""
        self.state = settle(self, self.state, name, world_T)

    def relocate(self, name: str, centre: FloatArray) -> None:
        """The belief after ``name``'s centre is seen at ``centre`` (:func:`relocate`)."""
        self.state = relocate(self, self.state, name, centre)

    def spill_point(self, container: str, tilted: FloatArray) -> FloatArray:
        """:func:`spill_point`."""
        return spill_point(self.layout, container, tilted)

    def spill_angle(self, container: str, food: str | None = None) -> float:
        """:func:`spill_angle` under the current belief."""
        return spill_angle(self.layout, self.state, container, food)

    def landing(self, container: str, tilted: FloatArray, height: float) -> FloatArray:
        """:func:`landing` under the current belief."""
        return landing(self.layout, self.state, container, tilted, height)

    def empty_into(self, container: str, target: str, tilted: FloatArray) -> list[str]:
        """The belief after pouring ``container`` over ``target`` (:func:`empty_into`);
        returns what was poured out."""
        out = empty_into(self, self.state, container, target, tilted)
        self.state = out.world
        return list(out.poured)
