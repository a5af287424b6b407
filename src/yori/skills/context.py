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

from yori.exceptions import UnknownNameError
from yori.kitchen.frames import rot_z
from yori.planning.joint_planner import MotionPlanner, ToolTarget

if TYPE_CHECKING:
    from yori.hardware.backend import Backend, JointState
    from yori.kitchen.layout import KitchenLayout
    from yori.skills.base import ControlMode
    from yori.world.loads import MassProperties

__all__ = ["Held", "PlanContext", "Runtime", "WorldState", "tool_rotation"]

FloatArray = NDArray[np.float64]
APPROACH_CLEARANCE = 0.10
"""Pre-grasp / retreat distance along the approach direction, m."""
LIFT = 0.06
"""Lift after a grasp and descent before a release, m."""
RECENTRE_STEPS = 3
RECENTRE_TOLERANCE = 0.005
"""How far (m) a held load's centre may end from where it was asked for (relaxed poses)."""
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
AXIS_HOPELESS = np.radians(5.0)
"""Tool-axis error (rad) of the best position-exact IK past which the exact tool axis is not
tried (it needs 0.6 deg)."""
LOOSE_GRIP = 0.5
"""Fraction of friction's hold (mu g) that a carrying motion may ask of food lying loose on a
held pan, plate or tray: the rest is margin for the container's tilt and the tracking error."""
CATCH_HEIGHT = 0.5
"""Food let go at most this far (m) above a container's bottom falls into it."""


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
    inside: dict[str, tuple[str, FloatArray]] = field(default_factory=dict)
    """Food resting in (or on) a container: object -> (container, container_T_object). It
    moves with the container, and its mass counts in the load of the arm that holds it."""

    def copy(self) -> WorldState:
        return copy.deepcopy(self)

    def holder_of(self, name: str) -> str | None:
        for arm, held in self.held.items():
            if held.name == name:
                return arm
        return None

    def contents(self, container: str) -> list[str]:
        """What rests in ``container`` (directly)."""
        return [name for name, (c, _) in self.inside.items() if c == container]


@dataclass
class PlanContext:
    """Everything a skill needs to plan (pure: no backend)."""

    planner: MotionPlanner
    layout: KitchenLayout
    state: WorldState
    with_waist: bool = True
    speed: float = 0.5
    collisions: Any = None
    """A :class:`~yori.world.collision.CollisionChecker` (None: no collision checks)."""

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
        spec = self.layout.tools().get(name) or self.layout.objects().get(name)
        return float(spec.mass) if spec is not None else 0.0

    def settle(self, name: str, world_T: FloatArray) -> None:
        """Belief update for food let go at ``world_T``: it comes to rest in the container
        below it (on its floor, or on top of a plate or tray -- or on top of food already
        there that it overlaps), or stays where it was let go."""
        self.state.inside.pop(name, None)
        self.state.poses[name] = world_T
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
                self.state.inside[name] = (other, rel)
                self.state.poses[name] = T_c @ rel
                return

    def centre(self, name: str) -> FloatArray:
        """Believed world position of an object's centre (its bounding box's middle)."""
        spec = self.layout.objects().get(name) or self.layout.tools().get(name)
        height = float(spec.size[2]) if spec is not None else 0.0
        return np.asarray((self.pose(name) @ np.array([0.0, 0.0, height / 2, 1.0]))[:3])

    def relocate(self, name: str, centre: FloatArray) -> None:
        """Belief update from an observation of where an object's centre is (food that slid
        or tumbled where the belief cannot follow: poured, tossed): it moves there, keeping
        its believed orientation and the container it rests in."""
        delta = np.asarray(centre, dtype=float) - self.centre(name)
        if name in self.state.inside:
            container, rel = self.state.inside[name]
            rel = rel.copy()
            rel[:3, 3] += self.pose(container)[:3, :3].T @ delta
            self.state.inside[name] = (container, rel)
            self.state.poses[name] = self.pose(name).copy()
            return
        T = self.pose(name).copy()
        T[:3, 3] += delta
        self.state.poses[name] = T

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
        spec = self.layout.tools().get(name) or self.layout.objects().get(name)
        if spec is None or spec.type not in CONTAINERS:
            return None
        size = (float(spec.size[0]), float(spec.size[1]), float(spec.size[2]))
        return size, size[2] if self._flat(name) else VESSEL_FLOOR

    def spill_point(self, container: str, tilted: FloatArray) -> FloatArray:
        """World point of ``container``'s rim that is lowest at world pose ``tilted``: where
        what it holds leaves it when it is tipped."""
        spec = self.layout.tools().get(container) or self.layout.objects().get(container)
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
        spec = self.layout.tools().get(container) or self.layout.objects().get(container)
        return spec is not None and spec.type in FLAT_CONTAINERS

    def _friction(self, container: str, food: str | None) -> float:
        """Contact friction of ``food`` (default: the most sticking of the contents) on
        ``container``: the larger of the two materials' coefficients, as MuJoCo combines them."""
        foods = [food] if food is not None else self.state.contents(container)
        names = [container, *foods]
        specs = [self.layout.tools().get(n) or self.layout.objects().get(n) for n in names]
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
        spec = self.layout.tools().get(container) or self.layout.objects().get(container)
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

    def top(self, name: str) -> float:
        """World height of the top of a tool/object (its believed pose plus its height) or of
        a frame."""
        z = float(self.location(name)[2, 3])
        spec = self.layout.tools().get(name) or self.layout.objects().get(name)
        return z + (float(spec.size[2]) if spec is not None else 0.0)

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

    def target(
        self, world_T_tcp: FloatArray, label: str, full_pose: bool = True, axis_weight: float = 1.0
    ) -> ToolTarget:
        """A planner target (body frame) from a world tool-point pose."""
        T = self.to_body(world_T_tcp)
        rotation = T[:3, :3].copy() if full_pose else None
        return ToolTarget(T[:3, 3].copy(), T[:3, 2].copy(), label, rotation, axis_weight)

    def reach(
        self,
        arm: str,
        world_T_tcp: FloatArray,
        label: str,
        q_from: FloatArray,
        recentre: bool = False,
    ) -> FloatArray:
        """IK for a world tool-point pose, relaxing orientation only as far as needed.

        Full pose first (6 constraints: needs the waist), then position + tool axis (what a 5-DoF
        arm can honour when the axis lies in its plane), then the position exactly with the tool
        axis turned as close to the requested one as the arm allows (task priority).
        ``recentre``: a relaxed pose puts the held load's centre (not the tool point) where the
        full pose would have (see :meth:`_recentre`): pouring over a plate, say.
        """
        return self.reach_relaxed(arm, world_T_tcp, label, q_from, recentre)[0]

    def reach_relaxed(
        self,
        arm: str,
        world_T_tcp: FloatArray,
        label: str,
        q_from: FloatArray,
        recentre: bool = False,
        relaxed: int = 0,
    ) -> tuple[FloatArray, int]:
        """:meth:`reach`, and how far it relaxed the orientation (0: full pose, 1: position +
        tool axis, 2: the axis as close as the arm allows). ``relaxed``: start there (a
        sequence of nearby targets, as a pour's aiming steps, skips the attempts that failed
        for the first of them: each failing IK burns all its restarts)."""
        from yori.exceptions import NoSolutionFound

        attempts = [(True, 1.0), (False, 1.0), (False, 0.5)]
        first = 0 if self.with_waist else 1
        error: NoSolutionFound | None = None
        for level in range(max(first, relaxed), len(attempts)):
            full, weight = attempts[level]
            try:
                if level == 1 and self._axis_hopeless(arm, world_T_tcp, label, q_from):
                    continue
                target = self.target(world_T_tcp, label, full, weight)
                q = self.planner.reach(arm, target, q_from, self.with_waist).q
                if full or not recentre:
                    return q, level
                return self._recentre(arm, world_T_tcp, label, q, weight), level
            except NoSolutionFound as exc:
                error = exc
        if error is None:  # pragma: no cover - attempts is never empty
            raise NoSolutionFound(f"{arm} arm: no IK attempt for {label}")
        raise error

    def _axis_hopeless(
        self, arm: str, world_T_tcp: FloatArray, label: str, q_from: FloatArray
    ) -> bool:
        """Whether the tool axis is out of the question at this position: the best axis the
        arm takes with the position met (the next attempt's IK, remembered by the planner) is
        off by more than :data:`AXIS_HOPELESS`. Most targets of a 5-DoF arm are such, and an
        IK that fails burns all its restarts."""
        from yori.exceptions import NoSolutionFound

        try:
            target = self.target(world_T_tcp, label, False, 0.5)
            best = self.planner.reach(arm, target, q_from, self.with_waist)
        except NoSolutionFound:
            return False  # its refinement lost the position: the exact axis may still do
        return best.axis_error > AXIS_HOPELESS

    def _recentre(
        self, arm: str, world_T_tcp: FloatArray, label: str, q: FloatArray, weight: float
    ) -> FloatArray:
        """With the orientation relaxed, the tool point is where asked but a held load (0.2 m
        out for a basket) swings with the orientation the arm could take: move the tool point
        so the load's centre is where the full pose would have put it (a few fixed-point steps)."""
        from yori.exceptions import NoSolutionFound

        held = self.state.held.get(arm)
        if held is None:
            return q
        spec = self.layout.tools().get(held.name) or self.layout.objects().get(held.name)
        height = float(spec.size[2]) if spec is not None else 0.0
        centre = held.tcp_T_object @ np.array([0.0, 0.0, height / 2.0, 1.0])
        goal = (world_T_tcp @ centre)[:3]
        best = q
        for _ in range(RECENTRE_STEPS):
            T = self.tcp(arm, best)
            miss = goal - (T @ centre)[:3]
            if float(np.linalg.norm(miss)) < RECENTRE_TOLERANCE:
                break
            aim = world_T_tcp.copy()
            aim[:3, 3] = T[:3, 3] + miss
            try:
                target = self.target(aim, label, False, weight)
                best = self.planner.reach(arm, target, best, self.with_waist).q
            except NoSolutionFound:
                break
        return best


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
