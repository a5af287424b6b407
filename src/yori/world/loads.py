"""Mass properties of what an arm carries: tools, objects and the food resting in them.

The simulation builds each tool and object from primitives (``yori.kitchen.geometry``) and
splits its mass over them by volume; the same split here gives the controller's payload model
the load's true centre of mass and rotational inertia (a basket's inertia about the wrist roll
is as large as its point-mass term, so a point mass halves the wrist's effective stiffness).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from yori.world.geometry import CellGeometry

if TYPE_CHECKING:
    from yori.kitchen.geometry import Prim
    from yori.kitchen.layout import KitchenLayout
    from yori.robot.model import RobotModel

__all__ = [
    "Loads",
    "MassProperties",
    "Payload",
    "body_mass_properties",
    "combine",
    "loaded_model",
    "loads_of",
    "payload",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MassProperties:
    """Mass (kg), centre of mass (m) and inertia about it (kg m^2), in one frame."""

    mass: float
    com: FloatArray
    inertia: FloatArray

    def moved(self, T: FloatArray) -> MassProperties:
        """The same body seen from a frame in which its own frame has pose ``T`` (4x4)."""
        R = T[:3, :3]
        return MassProperties(self.mass, R @ self.com + T[:3, 3], R @ self.inertia @ R.T)


def combine(parts: Iterable[MassProperties]) -> MassProperties:
    """Mass properties of rigidly joined parts (all in the same frame)."""
    items = [p for p in parts if p.mass > 0.0]
    mass = sum(p.mass for p in items)
    if mass <= 0.0:
        return MassProperties(0.0, np.zeros(3), np.zeros((3, 3)))
    com = sum((p.mass * p.com for p in items), np.zeros(3)) / mass
    inertia = np.zeros((3, 3))
    for p in items:
        d = p.com - com
        inertia += p.inertia + p.mass * (float(d @ d) * np.eye(3) - np.outer(d, d))
    return MassProperties(float(mass), com, inertia)


def body_mass_properties(layout: KitchenLayout, name: str, mass: float) -> MassProperties:
    """A tool's or object's mass properties in its body frame (origin at its bottom centre),
    ``mass`` split over its colliding primitives by volume as the simulation does."""
    from yori.kitchen.geometry import body_prims

    spec = layout.body(name)
    if spec is None:
        return MassProperties(mass, np.zeros(3), np.zeros((3, 3)))
    approach = layout.body_pose(name)[:3, :3].T @ layout.frame(f"{name}.grasp").approach
    prims = [p for p in body_prims(spec, approach) if p.collide]
    total = sum(p.volume for p in prims)
    if total <= 0.0:
        c = np.array([0.0, 0.0, float(spec.size[2]) / 2.0])
        return MassProperties(mass, c, np.zeros((3, 3)))
    return combine(_prim(p, mass * p.volume / total) for p in prims)


def _prim(p: Prim, m: float) -> MassProperties:
    """One primitive (box: half extents; cylinder: radius, half height along z; capsule:
    radius and end points, treated as a cylinder along its axis)."""
    size = np.asarray(p.size, dtype=float)
    fromto = p.fromto
    if fromto is not None:
        a, b = np.asarray(fromto[:3], dtype=float), np.asarray(fromto[3:], dtype=float)
        r, h = float(size[0]), float(np.linalg.norm(b - a)) / 2.0 + float(size[0])
        local = _cylinder(m, r, h)
        axis = (b - a) / max(float(np.linalg.norm(b - a)), 1e-12)
        R = _z_to(axis)
        return MassProperties(m, np.asarray((a + b) / 2.0, dtype=np.float64), R @ local @ R.T)
    centre = np.asarray(p.pos, dtype=np.float64)
    if p.type == "box":
        x, y, z = size[:3] ** 2
        return MassProperties(m, centre, m / 3.0 * np.diag([y + z, x + z, x + y]))
    return MassProperties(m, centre, _cylinder(m, float(size[0]), float(size[1])))


def _cylinder(m: float, r: float, h: float) -> FloatArray:
    """Inertia of a solid cylinder (radius ``r``, half height ``h``, axis z) about its centre."""
    side = m * (3.0 * r * r + 4.0 * h * h) / 12.0
    return np.diag([side, side, m * r * r / 2.0])


def _z_to(axis: FloatArray) -> FloatArray:
    """A rotation taking z onto ``axis`` (unit)."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    s, c = float(np.linalg.norm(v)), float(z @ axis)
    if s < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    k = v / s
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + s * K + (1.0 - c) * K @ K


Payload = tuple[float, tuple[float, ...], tuple[float, ...]]
"""A load as a hashable value: mass (kg), centre of mass and inertia about it (xx, yy, zz, xy,
xz, yz), in the holding arm's tool-point frame, rounded (a cache key for loaded models)."""
_UPPER = ((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2))


def payload(load: MassProperties) -> Payload:
    """``load`` as a :data:`Payload`."""
    return (
        round(load.mass, 4),
        tuple(round(float(v), 4) for v in load.com),
        tuple(round(float(load.inertia[i, j]), 6) for i, j in _UPPER),
    )


class Loads(dict[str, float]):
    """What each arm carries, kg (a segment's ``payloads``), with the full :data:`Payload` of
    each load in ``properties`` so the checks and the controller model the same body."""

    def __init__(self, properties: dict[str, Payload]) -> None:
        super().__init__({arm: p[0] for arm, p in properties.items()})
        self.properties = properties


def loaded_model(model: RobotModel, loads: Mapping[str, Payload | float]) -> RobotModel:
    """``model`` carrying ``loads`` (full payloads, or bare masses at the tool points; a
    :class:`Loads` contributes its full payloads)."""
    for arm, load in sorted(loads_of(loads).items()):
        if isinstance(load, tuple):
            mass, com, upper = load
            if mass > 0:
                inertia = np.zeros((3, 3))
                for (i, j), v in zip(_UPPER, upper, strict=True):
                    inertia[i, j] = inertia[j, i] = v
                model = model.with_payload(arm, mass, com, inertia)
        elif float(load) > 0:
            model = model.with_payload(arm, float(load))
    return model


def loads_of(payloads: Any) -> dict[str, Payload | float]:
    """The most detailed description a segment's ``payloads`` carries (see :class:`Loads`)."""
    props = getattr(payloads, "properties", None)
    return dict(props) if props is not None else dict(payloads)


class CarriedLoads(CellGeometry):
    """What each arm carries under the belief (a base of the planning context)."""

    def load(self, arm: str) -> float:
        """Mass (kg) ``arm`` carries: what it holds plus what rests in it."""
        held = self.state.held.get(arm)
        if held is None:
            return 0.0
        return held.mass + sum(self._mass(n) for n in self.state.contents(held.name))

    def load_properties(self, arm: str) -> MassProperties:
        """Mass properties, in ``arm``'s tool-point frame, of what it carries (what it holds and
        what rests in it), from the geometry the simulation is built from."""
        from yori.world.loads import MassProperties, body_mass_properties, combine

        held = self.state.held.get(arm)
        if held is None:
            return MassProperties(0.0, np.zeros(3), np.zeros((3, 3)))
        parts = [body_mass_properties(self.layout, held.name, held.mass).moved(held.tcp_T_object)]
        for name in self.state.contents(held.name):
            rel = self.state.inside[name][1]
            food = body_mass_properties(self.layout, name, self._mass(name))
            parts.append(food.moved(held.tcp_T_object @ rel))
        return combine(parts)

    def _mass(self, name: str) -> float:
        spec = self.layout.body(name)
        return float(spec.mass) if spec is not None else 0.0
