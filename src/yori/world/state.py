"""The belief about the cell: :class:`WorldState` (joints, where every tool and object is, what
each arm holds, what rests in which container) and :class:`Held`.

A ``WorldState`` is a value: frozen, its arrays read-only, its mappings read-only views. The
``with_*`` methods return a new state and leave the old one as it was, so a planner that tries
something and backs off keeps the state it started from by holding on to it (no copies, no
undo). The kinematic/dynamic checks advance a predicted state skill by skill; the executor
adopts the state a validated plan ends in, or re-plans from what it sees. Poses are world 4x4
matrices.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Held", "WorldState", "frozen_array"]

FloatArray = NDArray[np.float64]
_EMPTY: Mapping[str, Any] = MappingProxyType({})


def frozen_array(a: ArrayLike) -> FloatArray:
    """A read-only float copy of ``a`` (an already read-only float array is returned as is)."""
    if isinstance(a, np.ndarray) and not a.flags.writeable and a.dtype == np.float64:
        return a
    out = np.array(a, dtype=float)
    out.flags.writeable = False
    return out


def _frozen_map(m: Mapping[str, Any], convert: Any = None) -> Mapping[str, Any]:
    if isinstance(m, MappingProxyType):
        return m  # built by this module: already frozen
    return MappingProxyType({k: convert(v) if convert else v for k, v in m.items()})


def _frozen_inside(where: tuple[str, ArrayLike]) -> tuple[str, FloatArray]:
    return where[0], frozen_array(where[1])


@dataclass(frozen=True)
class Held:
    """An object held by an arm: its name and its pose in the arm's tool-point frame."""

    name: str
    tcp_T_object: FloatArray
    mass: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "tcp_T_object", frozen_array(self.tcp_T_object))


@dataclass(frozen=True)
class WorldState:
    """Belief about the cell (see module docstring)."""

    q: FloatArray
    poses: Mapping[str, FloatArray]
    held: Mapping[str, Held] = field(default_factory=lambda: _EMPTY)
    tool: Mapping[str, str] = field(default_factory=lambda: _EMPTY)
    """Tool mounted on each arm's tool changer (absent = bare flange)."""
    inside: Mapping[str, tuple[str, FloatArray]] = field(default_factory=lambda: _EMPTY)
    """Food resting in (or on) a container: object -> (container, container_T_object). It
    moves with the container, and its mass counts in the load of the arm that holds it."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", frozen_array(self.q))
        object.__setattr__(self, "poses", _frozen_map(self.poses, frozen_array))
        object.__setattr__(self, "held", _frozen_map(self.held))
        object.__setattr__(self, "tool", _frozen_map(self.tool))
        object.__setattr__(self, "inside", _frozen_map(self.inside, _frozen_inside))

    def copy(self) -> WorldState:
        """The state itself: it is immutable (kept for callers that snapshot)."""
        return self

    # -- new states ------------------------------------------------------------------------
    def with_q(self, q: ArrayLike) -> WorldState:
        """The same belief with the joints at ``q``."""
        return replace(self, q=frozen_array(q))

    def with_pose(self, name: str, world_T: ArrayLike) -> WorldState:
        """``name`` resting at ``world_T`` (a world pose)."""
        return replace(self, poses=_updated(self.poses, name, frozen_array(world_T)))

    def with_held(self, arm: str, held: Held | None) -> WorldState:
        """``arm`` holding ``held`` (None: holding nothing)."""
        return replace(self, held=_updated(self.held, arm, held))

    def with_tool(self, arm: str, tool: str | None) -> WorldState:
        """``arm`` wearing ``tool`` on its tool changer (None: bare flange)."""
        return replace(self, tool=_updated(self.tool, arm, tool))

    def with_inside(self, name: str, where: tuple[str, ArrayLike] | None) -> WorldState:
        """Food ``name`` resting in ``where = (container, container_T_object)`` (None: loose)."""
        return replace(
            self,
            inside=_updated(self.inside, name, None if where is None else _frozen_inside(where)),
        )

    def rebased(self, before: WorldState | None, after: WorldState) -> WorldState:
        """This belief with what changed from ``before`` to ``after`` (one step's effect, as
        planned) applied on top: the joints that moved, the bodies that moved, were taken,
        let go, mounted or put in; everything else as it is here. ``before`` None: ``after``."""
        if before is None:
            return after
        moved = np.asarray(after.q) != np.asarray(before.q)
        q = np.where(moved, after.q, self.q)
        return WorldState(
            q,
            _merged(self.poses, before.poses, after.poses),
            _merged(self.held, before.held, after.held),
            _merged(self.tool, before.tool, after.tool),
            _merged(self.inside, before.inside, after.inside),
        )

    # -- queries -----------------------------------------------------------------------------
    def holder_of(self, name: str) -> str | None:
        for arm, held in self.held.items():
            if held.name == name:
                return arm
        return None

    def contents(self, container: str) -> list[str]:
        """What rests in ``container`` (directly)."""
        return [name for name, (c, _) in self.inside.items() if c == container]


def _updated(m: Mapping[str, Any], key: str, value: Any) -> Mapping[str, Any]:
    """A read-only copy of ``m`` with ``key`` set to ``value`` (removed when None)."""
    out = dict(m)
    if value is None:
        out.pop(key, None)
    else:
        out[key] = value
    return MappingProxyType(out)


def _same(a: Any, b: Any) -> bool:
    if a is b:
        return True
    if a is None or b is None:
        return False
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(a, b))
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, Held) and isinstance(b, Held):
        return a.name == b.name and a.mass == b.mass and _same(a.tcp_T_object, b.tcp_T_object)
    return bool(a == b)


def _merged(now: Mapping[str, Any], before: Mapping[str, Any], after: Mapping[str, Any]) -> Any:
    """``now`` with the entries that differ between ``before`` and ``after`` set as in
    ``after`` (removed where ``after`` has none)."""
    out = dict(now)
    for key in set(before) | set(after):
        if not _same(before.get(key), after.get(key)):
            if key in after:
                out[key] = after[key]
            else:
                out.pop(key, None)
    return out
