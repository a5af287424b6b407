"""The channels of a YORI run log and their JSON Schemas (draft 2020-12).

Every message is JSON (MCAP message encoding ``json``) described by a JSON Schema (MCAP schema
encoding ``jsonschema``), the combination Foxglove opens without plug-ins. Each message carries
``timestamp`` ({sec, nsec}, Foxglove's time type: the run's wall-clock start plus ``t``) and
``t`` (seconds since the backend connected, the control loop's clock).

The schemas follow the rules of Foxglove's JSON Schema reader: self-contained (no ``$ref``),
one string ``type`` per field (no nullable unions: an optional field is left out, not null),
``properties`` on every object (``{}`` for free-form ones such as ``details``). The one
departure: NaN / infinity inside a joint array is written as null (JSON has no NaN).

Topics use one ``left/`` / ``right/`` convention (STYLE.md 6):

=========================  =====================  ==========================================
topic                      schema                 what
=========================  =====================  ==========================================
``/run``                   yori.RunInfo           recipe, backend, versions, start time
``/plan``                  yori.Plan              the compiled plan tree, once at start
``/joint_states``          yori.JointState        measured q, dq, tau (1 kHz default)
``/joint_commands``        yori.JointCommand      mode-3 command and the applied torque
``/left/tool_pose``        foxglove.PoseInFrame   left tool pose (100 Hz default)
``/right/tool_pose``       foxglove.PoseInFrame   right tool pose
``/objects/<name>/pose``   foxglove.PoseInFrame   object poses (simulation)
``/events``                yori.Event             step and run life cycle, retries, faults
``/faults``                yori.Fault             backend faults (joint, code, reason)
``/appliances``            yori.ApplianceStatus   appliance status fields
``/report``                yori.Report            the final report
=========================  =====================  ==========================================

``docs/telemetry.md`` lists every field; a test keeps the two in step.
"""

from __future__ import annotations

import enum
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from typing import Any

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.robot.description import ARMS

__all__ = [
    "CHANNELS",
    "JSON_SCHEMA_DIALECT",
    "MESSAGE_ENCODING",
    "OBJECT_POSE_PATTERN",
    "SCHEMA_ENCODING",
    "ChannelSpec",
    "EventKind",
    "channel_for_topic",
    "object_pose_topic",
    "schema_bytes",
    "tool_pose_topic",
    "validate_message",
]

JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
MESSAGE_ENCODING = "json"
SCHEMA_ENCODING = "jsonschema"


class EventKind(enum.StrEnum):
    """What an ``/events`` message reports."""

    RUN_STARTED = "run_started"
    RUN_FINISHED = "run_finished"
    STEP_STARTED = "step_started"
    STEP_SUCCEEDED = "step_succeeded"
    STEP_FAILED = "step_failed"
    STEP_CANCELLED = "step_cancelled"
    RETRY = "retry"
    FAULT = "fault"
    SAFE_STOP = "safe_stop"
    INTERRUPTED = "interrupted"

    @classmethod
    def parse(cls, kind: str | EventKind) -> EventKind:
        try:
            return cls(kind)
        except ValueError:
            raise UnknownNameError("event kind", str(kind), [k.value for k in cls]) from None


# ---------------------------------------------------------------- building blocks (inlined)


def _time() -> dict[str, Any]:
    return {
        "type": "object",
        "title": "time",
        "description": "wall-clock time: run start (unix epoch) plus t",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
        },
        "required": ["sec", "nsec"],
        "additionalProperties": False,
    }


def _t() -> dict[str, Any]:
    return {"type": "number", "description": "seconds since the backend connected"}


def _numbers(what: str) -> dict[str, Any]:
    """An array of numbers per joint (the one exception to the schema: NaN/inf become null)."""
    return {
        "type": "array",
        "items": {"type": "number"},
        "description": what + " (joint order of `names` / the /run joint_names)",
    }


def _xyz(*axes: str) -> dict[str, Any]:
    return {
        "type": "object",
        "properties": {a: {"type": "number"} for a in axes},
        "required": list(axes),
    }


def _obj(
    title: str, description: str, props: dict[str, Any], required: list[str]
) -> dict[str, Any]:
    return {
        "$schema": JSON_SCHEMA_DIALECT,
        "title": title,
        "description": description,
        "type": "object",
        "properties": props,
        "required": required,
    }


def _str(description: str = "") -> dict[str, Any]:
    return {"type": "string", "description": description} if description else {"type": "string"}


def _any_object(description: str) -> dict[str, Any]:
    """An object of any fields ("properties": {} because Foxglove iterates properties)."""
    return {"type": "object", "properties": {}, "description": description}


def _stamped(props: dict[str, Any]) -> dict[str, Any]:
    return {"timestamp": _time(), "t": _t(), **props}


# ---------------------------------------------------------------- the schemas


def _joint_state() -> dict[str, Any]:
    return _obj(
        "yori.JointState",
        "Measured joint state of every joint (hardware: BEAR status; simulation: MuJoCo).",
        _stamped(
            {
                "names": {"type": "array", "items": {"type": "string"}},
                "q": _numbers("joint positions, rad"),
                "dq": _numbers("joint velocities, rad/s"),
                "tau": _numbers("measured (hardware) or applied (simulation) torque, N m"),
                "temperature": _numbers("winding temperature, degC (absent: not measured)"),
                "fresh": {"type": "boolean", "description": "false: not refreshed this tick"},
            }
        ),
        ["timestamp", "t", "names", "q", "dq", "tau"],
    )


def _joint_command() -> dict[str, Any]:
    return _obj(
        "yori.JointCommand",
        "The mode-3 command: tau = tau_ff + kp (q - q_meas) + kd (dq - dq_meas).",
        _stamped(
            {
                "tau_ff": _numbers("feed-forward torque, N m"),
                "q": _numbers("position target, rad (absent: none)"),
                "dq": _numbers("velocity target, rad/s (absent: zero)"),
                "kp": _numbers("stiffness, N m/rad (absent: zero)"),
                "kd": _numbers("damping, N m s/rad (absent: zero)"),
                "tau_applied": _numbers("torque the command produced at that state, N m"),
            }
        ),
        ["timestamp", "t", "tau_ff"],
    )


def _pose() -> dict[str, Any]:
    pose = {
        "type": "object",
        "properties": {"position": _xyz("x", "y", "z"), "orientation": _xyz("x", "y", "z", "w")},
        "required": ["position", "orientation"],
    }
    return _obj(
        "foxglove.PoseInFrame",
        "A pose in a frame (Foxglove PoseInFrame plus t); orientation is a unit quaternion.",
        _stamped({"frame_id": {"type": "string"}, "pose": pose}),
        ["timestamp", "t", "frame_id", "pose"],
    )


def _event() -> dict[str, Any]:
    return _obj(
        "yori.Event",
        "A step or run life-cycle event.",
        _stamped(
            {
                "kind": {"type": "string", "enum": [k.value for k in EventKind]},
                "step_id": _str("the step's id in the plan (absent: not about a step)"),
                "step_name": _str("skill or step name"),
                "source": {
                    "type": "string",
                    "pattern": r"^.+:\d+:\d+$",
                    "description": "recipe position file:line:col",
                },
                "arms": {"type": "array", "items": {"type": "string", "enum": list(ARMS)}},
                "message": {"type": "string"},
                "details": _any_object("kind-specific values"),
            }
        ),
        ["timestamp", "t", "kind", "arms", "message", "details"],
    )


def _fault() -> dict[str, Any]:
    return _obj(
        "yori.Fault",
        "A fault a backend detected (BEAR error bits, lost replies, limits, ...).",
        _stamped(
            {
                "joint": _str("the joint (absent: bus-wide)"),
                "code": {"type": "string"},
                "reason": {"type": "string"},
                "details": _any_object("measured values"),
            }
        ),
        ["timestamp", "t", "code", "reason", "details"],
    )


def _appliance() -> dict[str, Any]:
    value = {"type": ["number", "string", "boolean", "null"]}
    return _obj(
        "yori.ApplianceStatus",
        "Status fields of one appliance module (SI units).",
        _stamped(
            {
                "appliance": {"type": "string", "description": "appliance id in the kitchen"},
                "type": {"type": "string", "description": "appliance type (deep_fryer, ...)"},
                "status": {**_any_object("status fields"), "additionalProperties": value},
            }
        ),
        ["timestamp", "t", "appliance", "type", "status"],
    )


def _wrapper(title: str, key: str, description: str) -> Callable[[], dict[str, Any]]:
    def build() -> dict[str, Any]:
        props = _stamped({key: _any_object(description)})
        return _obj(title, description, props, ["timestamp", "t", key])

    return build


def _run() -> dict[str, Any]:
    return _obj(
        "yori.RunInfo",
        "What ran: recipe, backend, software versions, start time, joint order.",
        {
            "timestamp": _time(),
            "recipe": _str("recipe path as given (absent: none)"),
            "backend": {"type": "string"},
            "yori_version": {"type": "string"},
            "git_sha": _str("commit of the yori checkout, -dirty if modified (absent: unknown)"),
            "start_time": {"type": "string", "description": "ISO 8601, UTC"},
            "joint_names": {"type": "array", "items": {"type": "string"}},
            "details": _any_object("anything else the executor records"),
        },
        ["timestamp", "backend", "yori_version", "start_time", "joint_names"],
    )


@dataclass(frozen=True)
class ChannelSpec:
    """One kind of channel: topic (or topic pattern), schema name and schema."""

    topic: str
    schema_name: str
    description: str
    build: Callable[[], dict[str, Any]]

    @property
    def schema(self) -> dict[str, Any]:
        return _schema(self.schema_name)


_SPECS: tuple[ChannelSpec, ...] = (
    ChannelSpec("/run", "yori.RunInfo", "run metadata, once at start", _run),
    ChannelSpec(
        "/plan", "yori.Plan", "compiled plan tree", _wrapper("yori.Plan", "plan", "The plan tree.")
    ),
    ChannelSpec("/joint_states", "yori.JointState", "measured joint state", _joint_state),
    ChannelSpec("/joint_commands", "yori.JointCommand", "joint command", _joint_command),
    ChannelSpec("/left/tool_pose", "foxglove.PoseInFrame", "left tool pose", _pose),
    ChannelSpec("/right/tool_pose", "foxglove.PoseInFrame", "right tool pose", _pose),
    ChannelSpec("/objects/<name>/pose", "foxglove.PoseInFrame", "object pose", _pose),
    ChannelSpec("/events", "yori.Event", "life-cycle events", _event),
    ChannelSpec("/faults", "yori.Fault", "backend faults", _fault),
    ChannelSpec("/appliances", "yori.ApplianceStatus", "appliance status", _appliance),
    ChannelSpec(
        "/report",
        "yori.Report",
        "final report",
        _wrapper("yori.Report", "report", "The final run report."),
    ),
)

#: Every channel kind by topic (``/objects/<name>/pose`` stands for all object topics).
CHANNELS: dict[str, ChannelSpec] = {s.topic: s for s in _SPECS}
OBJECT_POSE_PATTERN = re.compile(r"^/objects/([A-Za-z0-9_.\-]+)/pose$")
_NAME = re.compile(r"^[A-Za-z0-9_.\-]+$")


@cache
def _schema(name: str) -> dict[str, Any]:
    for spec in _SPECS:
        if spec.schema_name == name:
            return spec.build()
    raise UnknownNameError("schema", name, {s.schema_name for s in _SPECS})


@cache
def schema_bytes(name: str) -> bytes:
    """The schema ``name`` as the bytes stored in the MCAP Schema record."""
    return json.dumps(_schema(name), separators=(",", ":"), sort_keys=True).encode()


def tool_pose_topic(arm: str) -> str:
    if arm not in ARMS:
        raise UnknownNameError("arm", arm, ARMS)
    return f"/{arm}/tool_pose"


def object_pose_topic(name: str) -> str:
    if not _NAME.match(name):
        raise InvalidInputError(
            f"object name {name!r} cannot be a topic: use letters, digits, '_', '.', '-'"
        )
    return f"/objects/{name}/pose"


def channel_for_topic(topic: str) -> ChannelSpec:
    """The channel kind of a concrete topic."""
    if topic in CHANNELS:
        return CHANNELS[topic]
    if OBJECT_POSE_PATTERN.match(topic):
        return CHANNELS["/objects/<name>/pose"]
    raise UnknownNameError("topic", topic, CHANNELS)


@cache
def _validator(name: str) -> Any:
    from yori._optional import require

    jsonschema = require("jsonschema")
    schema = _schema(name)
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


def validate_message(topic: str, message: dict[str, Any]) -> list[str]:
    """Schema errors of one decoded message (empty when valid). Needs ``jsonschema``."""
    validator = _validator(channel_for_topic(topic).schema_name)
    return [
        f"{'/'.join(str(p) for p in e.absolute_path) or '<root>'}: {e.message}"
        for e in validator.iter_errors(message)
    ]
