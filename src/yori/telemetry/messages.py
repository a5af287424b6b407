"""Pure builders of the JSON messages of :mod:`yori.telemetry.schemas` (no I/O).

Each ``*_message`` function returns the dict that the writer serialises; keeping them pure makes
every message checkable against its schema without writing a file. Numbers are written with
Python's shortest round-trip ``repr`` (exact), non-finite numbers as ``null`` (JSON has no NaN).
"""

from __future__ import annotations

import dataclasses
import enum
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError
from yori.hardware.backend import BackendFault, JointCommand, JointState

__all__ = [
    "FastEncoder",
    "appliance_message",
    "dumps",
    "event_message",
    "fault_message",
    "joint_command_message",
    "joint_state_message",
    "pose_message",
    "quaternion_from_matrix",
    "stamp",
    "to_jsonable",
]


def stamp(ns: int) -> dict[str, int]:
    """Foxglove time {sec, nsec} of an epoch time in nanoseconds."""
    sec, nsec = divmod(int(ns), 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def _array(x: ArrayLike | None) -> list[float | None] | None:
    """A float array as a list, non-finite entries as None."""
    if x is None:
        return None
    a = np.asarray(x, dtype=float).reshape(-1)
    out: list[float | None] = a.tolist()
    if not np.isfinite(a).all():
        out = [v if v is not None and math.isfinite(v) else None for v in out]
    return out


def _checked(name: str, x: ArrayLike | None, n: int) -> list[float | None] | None:
    out = _array(x)
    if out is not None and len(out) != n:
        raise InvalidInputError(f"telemetry: {name} has {len(out)} values for {n} joints")
    return out


def _without_none(message: dict[str, Any], *optional: str) -> dict[str, Any]:
    """Leave out optional fields that are None (absent = not given; no nullable types, which
    Foxglove's JSON Schema reader does not accept)."""
    for key in optional:
        if message[key] is None:
            del message[key]
    return message


def joint_state_message(
    state: JointState, names: Sequence[str], ts: dict[str, int]
) -> dict[str, Any]:
    n = len(names)
    m = {
        "timestamp": ts,
        "t": float(state.t),
        "names": list(names),
        "q": _checked("q", state.q, n),
        "dq": _checked("dq", state.dq, n),
        "tau": _checked("tau", state.tau, n),
        "temperature": _checked("temperature", state.temperature, n),
        "fresh": bool(state.fresh),
    }
    return _without_none(m, "temperature")


def joint_command_message(
    t: float, command: JointCommand, applied: ArrayLike | None, n: int, ts: dict[str, int]
) -> dict[str, Any]:
    m = {
        "timestamp": ts,
        "t": float(t),
        "tau_ff": _checked("tau_ff", command.tau_ff, n),
        "q": _checked("q", command.q, n),
        "dq": _checked("dq", command.dq, n),
        "kp": _checked("kp", command.kp, n),
        "kd": _checked("kd", command.kd, n),
        "tau_applied": _checked("tau_applied", applied, n),
    }
    return _without_none(m, "q", "dq", "kp", "kd", "tau_applied")


def quaternion_from_matrix(R: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """Unit quaternion (x, y, z, w), w >= 0, of a rotation matrix (Shepperd's method)."""
    m = np.asarray(R, dtype=float)
    m00, m01, m02 = float(m[0, 0]), float(m[0, 1]), float(m[0, 2])
    m10, m11, m12 = float(m[1, 0]), float(m[1, 1]), float(m[1, 2])
    m20, m21, m22 = float(m[2, 0]), float(m[2, 1]), float(m[2, 2])
    tr = m00 + m11 + m22
    if tr > 0.0:
        s = 2.0 * math.sqrt(1.0 + tr)
        w, x, y, z = 0.25 * s, (m21 - m12) / s, (m02 - m20) / s, (m10 - m01) / s
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        w, x, y, z = (m21 - m12) / s, 0.25 * s, (m01 + m10) / s, (m02 + m20) / s
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        w, x, y, z = (m02 - m20) / s, (m01 + m10) / s, 0.25 * s, (m12 + m21) / s
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        w, x, y, z = (m10 - m01) / s, (m02 + m20) / s, (m12 + m21) / s, 0.25 * s
    norm = math.sqrt(w * w + x * x + y * y + z * z)
    sign = -1.0 if w < 0.0 else 1.0
    k = sign / norm
    return (x * k, y * k, z * k, w * k)


def pose_message(t: float, T: ArrayLike, frame_id: str, ts: dict[str, int]) -> dict[str, Any]:
    M = np.asarray(T, dtype=float)
    if M.shape != (4, 4) or not np.isfinite(M).all():
        raise InvalidInputError(f"telemetry: a pose must be a finite 4x4 matrix, got {M.shape}")
    x, y, z, w = quaternion_from_matrix(M[:3, :3])
    return {
        "timestamp": ts,
        "t": float(t),
        "frame_id": frame_id,
        "pose": {
            "position": {"x": float(M[0, 3]), "y": float(M[1, 3]), "z": float(M[2, 3])},
            "orientation": {"x": x, "y": y, "z": z, "w": w},
        },
    }


def event_message(
    t: float,
    kind: str,
    ts: dict[str, int],
    *,
    step_id: str | None,
    step_name: str | None,
    source: str | None,
    arms: Sequence[str],
    message: str,
    details: Mapping[str, Any] | None,
) -> dict[str, Any]:
    m = {
        "timestamp": ts,
        "t": float(t),
        "kind": kind,
        "step_id": step_id,
        "step_name": step_name,
        "source": source,
        "arms": list(arms),
        "message": message,
        "details": to_jsonable(dict(details or {})),
    }
    return _without_none(m, "step_id", "step_name", "source")


def fault_message(t: float, fault: BackendFault, ts: dict[str, int]) -> dict[str, Any]:
    m = {
        "timestamp": ts,
        "t": float(t),
        "joint": fault.joint,
        "code": fault.code,
        "reason": fault.reason,
        "details": to_jsonable(dict(fault.details)),
    }
    return _without_none(m, "joint")


def appliance_message(
    t: float, appliance: str, type_name: str, status: Mapping[str, Any], ts: dict[str, int]
) -> dict[str, Any]:
    return {
        "timestamp": ts,
        "t": float(t),
        "appliance": appliance,
        "type": type_name,
        "status": to_jsonable(dict(status)),
    }


def discrete_fields(status: Mapping[str, Any]) -> tuple[tuple[str, Any], ...]:
    """The (name, value) pairs of a status that are not numbers (flags, states, texts), sorted
    by name: a change in them is logged at once. (Called for every appliance at 50 Hz: the usual
    value types are told apart by their type before the ``isinstance`` test.)"""
    fields = [
        (k, v)
        for k, v in status.items()
        if type(v) not in _NUMBERS and (type(v) in _NOT_NUMBERS or not _is_number(v))
    ]
    fields.sort()
    return tuple(fields)


_NUMBERS, _NOT_NUMBERS = frozenset({float, int}), frozenset({bool, str, type(None)})


class DiscreteFields:
    """:func:`discrete_fields` of each appliance's latest status, remembered for a read-only
    mapping (``MappingProxyType``: an ``ApplianceStatus``'s ``values``, replaced, never changed,
    when a new reply arrives): the executor offers every status 50 times a simulated second and
    one of them is new each time."""

    def __init__(self) -> None:
        self._last: dict[str, tuple[Mapping[str, Any], tuple[tuple[str, Any], ...]]] = {}
        self.logged: dict[str, tuple[tuple[str, Any], ...]] = {}
        """The discrete fields last written, per appliance (the run log's to keep)."""

    def of(self, appliance: str, status: Mapping[str, Any]) -> tuple[tuple[str, Any], ...]:
        last = self._last.get(appliance)
        if last is not None and last[0] is status:
            return last[1]
        fields = discrete_fields(status)
        if isinstance(status, MappingProxyType):
            self._last[appliance] = (status, fields)
        return fields


def _is_number(v: Any) -> bool:
    kind = type(v)
    if kind in _NUMBERS or kind in _NOT_NUMBERS:
        return kind in _NUMBERS
    return isinstance(v, int | float) and not isinstance(v, bool)


_STATE_KEYS = ("q", "dq", "tau", "temperature")
_COMMAND_KEYS = ("tau_ff", "q", "dq", "kp", "kd", "tau_applied")


class FastEncoder:
    """The writer's hot path: joint-state and joint-command JSON by one ``%``-format each.

    Gives the same JSON values as :func:`joint_state_message` / :func:`joint_command_message`
    + :func:`dumps` at about a third of the cost (``json`` spends its time in ``float.__repr__``
    and per-object overhead). Floats are written with ``digits`` significant digits: 17
    (default) round-trips every float64 exactly; 9 is float32-exact, about twice as fast to
    format and about half the size. ``t`` must be finite (the writer checks it).
    """

    def __init__(self, names: Sequence[str], digits: int = 17) -> None:
        if not 1 <= digits <= 17:
            raise InvalidInputError(f"telemetry: digits must be within 1..17, got {digits}")
        self.n = len(names)
        self.digits = digits
        self._names = json.dumps(list(names), separators=(",", ":"))
        self._array_fmt = "[" + ",".join([f"%.{digits}g"] * self.n) + "]"
        self._formats: dict[tuple[tuple[str, ...], tuple[bool, ...]], str] = {}

    def _format(self, keys: tuple[str, ...], present: tuple[bool, ...]) -> str:
        fmt = self._formats.get((keys, present))
        if fmt is None:
            parts = [f'"{k}":{self._array_fmt}' for k, p in zip(keys, present, strict=True) if p]
            fmt = self._formats[(keys, present)] = ",".join(parts)
        return fmt

    def fields(self, keys: tuple[str, ...], arrays: Sequence[ArrayLike | None]) -> str:
        """``"k1":[...],"k3":[...]``: each array exactly ``n`` numbers; None arrays left out.

        The first array must not be None (the messages start with a required one)."""
        values = []
        for key, x in zip(keys, arrays, strict=True):
            if x is None:
                continue
            a = np.asarray(x, dtype=float).reshape(-1)
            if a.shape[0] != self.n:
                raise InvalidInputError(
                    f"telemetry: {key} has {a.shape[0]} values for {self.n} joints"
                )
            values.append(a)
        flat = np.concatenate(values) if values else np.zeros(0)
        if not np.isfinite(flat).all():  # rare: write null for NaN / inf the slow way
            return ",".join(
                f'"{k}":{json.dumps(_array(x), separators=(",", ":"))}'
                for k, x in zip(keys, arrays, strict=True)
                if x is not None
            )
        present = tuple(x is not None for x in arrays)
        return self._format(keys, present) % tuple(flat.tolist())

    def joint_state(self, state: JointState, ns: int) -> bytes:
        sec, nsec = divmod(ns, 1_000_000_000)
        body = self.fields(_STATE_KEYS, (state.q, state.dq, state.tau, state.temperature))
        return (
            '{"timestamp":{"sec":%d,"nsec":%d},"t":%r,"names":%s,%s,"fresh":%s}'
            % (sec, nsec, float(state.t), self._names, body, "true" if state.fresh else "false")
        ).encode()

    def joint_command(
        self, t: float, command: JointCommand, applied: ArrayLike | None, ns: int
    ) -> bytes:
        sec, nsec = divmod(ns, 1_000_000_000)
        c = command
        body = self.fields(_COMMAND_KEYS, (c.tau_ff, c.q, c.dq, c.kp, c.kd, applied))
        return (
            '{"timestamp":{"sec":%d,"nsec":%d},"t":%r,%s}' % (sec, nsec, float(t), body)
        ).encode()


def to_jsonable(obj: Any) -> Any:
    """Plain JSON values of ``obj``: pydantic models, dataclasses, enums, numpy, paths, sets."""
    kind = type(obj)  # the common exact types first (every logged status): the same answers
    if kind is float:
        return obj if math.isfinite(obj) else None
    if kind is str or kind is int or kind is bool:
        return obj
    if kind is dict:
        return {str(to_jsonable(k)): to_jsonable(v) for k, v in obj.items()}
    if obj is None or isinstance(obj, bool | int | str):
        return obj
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, enum.Enum):
        return to_jsonable(obj.value)
    if isinstance(obj, Mapping):
        return {str(to_jsonable(k)): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, list | tuple | set | frozenset):
        items = sorted(obj, key=repr) if isinstance(obj, set | frozenset) else obj
        return [to_jsonable(v) for v in items]
    if isinstance(obj, Path):
        return str(obj)
    dump = getattr(obj, "model_dump", None)
    if callable(dump):
        return to_jsonable(dump(mode="json"))
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_jsonable(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    to_dict = getattr(obj, "to_dict", None)
    if callable(to_dict):
        return to_jsonable(to_dict())
    return str(obj)


_COMPACT = json.JSONEncoder(separators=(",", ":"), allow_nan=False)
"""What ``json.dumps(..., separators=(",", ":"), allow_nan=False)`` builds on every call."""


def dumps(message: Mapping[str, Any]) -> bytes:
    """Compact JSON bytes; falls back to :func:`to_jsonable` for non-JSON values (NaN, numpy)."""
    try:
        return _COMPACT.encode(message).encode()
    except (TypeError, ValueError):
        return _COMPACT.encode(to_jsonable(message)).encode()
