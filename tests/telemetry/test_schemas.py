"""Every channel's JSON Schema is valid draft 2020-12 and every logged message validates."""

from __future__ import annotations

import json
import re
from pathlib import Path

import jsonschema
import numpy as np
import pytest

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.backend import JointCommand, JointState
from yori.telemetry import CHANNELS, EventKind, LogScanner, validate_message
from yori.telemetry import messages as msg
from yori.telemetry.schemas import (
    JSON_SCHEMA_DIALECT,
    channel_for_topic,
    object_pose_topic,
    schema_bytes,
    tool_pose_topic,
)

from .synthetic import SyntheticRun

DOCS = Path(__file__).resolve().parents[2] / "docs" / "telemetry.md"


@pytest.mark.parametrize("topic", sorted(CHANNELS))
def test_schema_is_valid_draft_2020_12(topic: str) -> None:
    schema = CHANNELS[topic].schema
    assert schema["$schema"] == JSON_SCHEMA_DIALECT
    jsonschema.Draft202012Validator.check_schema(schema)
    assert "$ref" not in json.dumps(schema)  # Foxglove needs self-contained schemas
    assert json.loads(schema_bytes(CHANNELS[topic].schema_name)) == schema


_FOXGLOVE_TYPES = {"boolean", "string", "number", "integer", "object", "array"}


def _foxglove_parse(schema: dict[str, object], where: str) -> None:
    """The rules of Foxglove's JSON Schema reader (mcap-support parseJsonSchema): objects list
    ``properties``, every field has one string ``type``, array items too, no ``oneOf`` other
    than numeric constants."""
    assert schema.get("type") == "object", where
    props = schema.get("properties")
    assert isinstance(props, dict), f"{where}: an object needs properties"
    for name, field in props.items():
        here = f"{where}.{name}"
        assert "oneOf" not in field, here
        assert field.get("type") in _FOXGLOVE_TYPES, f"{here}: type {field.get('type')!r}"
        assert field.get("contentEncoding") in (None, "base64"), here
        if field["type"] == "object":
            _foxglove_parse(field, here)
        elif field["type"] == "array":
            items = field["items"]
            assert items.get("type") in _FOXGLOVE_TYPES - {"array"}, f"{here}[]"
            if items["type"] == "object":
                _foxglove_parse(items, here + "[]")


@pytest.mark.parametrize("topic", sorted(CHANNELS))
def test_schema_is_readable_by_foxglove(topic: str) -> None:
    _foxglove_parse(CHANNELS[topic].schema, CHANNELS[topic].schema_name)


def test_every_logged_message_validates(synthetic_run: SyntheticRun) -> None:
    seen: set[str] = set()
    per_topic: dict[str, int] = {}
    for m in LogScanner(synthetic_run.path):
        if m.raw is not None:  # a binary joint block: no JSON schema (tests/telemetry/test_blocks)
            continue
        i = per_topic[m.topic] = per_topic.get(m.topic, 0) + 1
        if i > 20 and i % 10:  # high-rate channels: the first 20, then every 10th
            continue
        errors = validate_message(m.topic, m.data)
        assert errors == [], (m.topic, errors)
        seen.add(channel_for_topic(m.topic).topic)
    assert seen == set(CHANNELS)  # the synthetic run exercises every channel kind


def test_validation_catches_bad_messages() -> None:
    ts = {"sec": 1, "nsec": 5}
    event = msg.event_message(
        0.5, "step_started", ts, step_id="a", step_name=None, source="r.yaml:1:2", arms=["left"],
        message="", details={},
    )  # fmt: skip
    assert validate_message("/events", event) == []
    assert validate_message("/events", {**event, "kind": "exploded"})
    assert validate_message("/events", {**event, "arms": ["middle"]})
    assert validate_message("/events", {**event, "source": "no position"})
    assert validate_message("/events", {**event, "timestamp": {"sec": 1, "nsec": 10**9}})
    missing = dict(event)
    del missing["kind"]
    assert any("kind" in e for e in validate_message("/events", missing))


def _state(rng: np.random.Generator, n: int, bad: bool) -> JointState:
    q, dq, tau = rng.normal(size=(3, n)) * 10.0 ** rng.integers(-6, 3, size=(3, n))
    if bad:
        q[2], dq[0], tau[n - 1] = np.nan, np.inf, -np.inf
    return JointState(t=float(rng.uniform(0, 100)), q=q, dq=dq, tau=tau, fresh=not bad)


@pytest.mark.parametrize("bad", [False, True])
def test_fast_encoder_equals_reference_messages(rng: np.random.Generator, bad: bool) -> None:
    names = [f"j{i}" for i in range(11)]
    enc = msg.FastEncoder(names)
    for _ in range(20):
        s = _state(rng, 11, bad)
        ns = int(rng.integers(0, 2**62))
        ref = msg.joint_state_message(s, names, msg.stamp(ns))
        got = json.loads(enc.joint_state(s, ns))
        assert got == ref
        cmd = JointCommand(tau_ff=s.tau, q=s.q, kd=np.abs(s.dq))
        ref_c = msg.joint_command_message(s.t, cmd, s.q, 11, msg.stamp(ns))
        got_c = json.loads(enc.joint_command(s.t, cmd, s.q, ns))
        assert got_c == ref_c and "kp" not in got_c and "dq" not in got_c
        assert "temperature" not in got  # absent, not null
        if not bad:
            assert validate_message("/joint_states", got) == []
            assert validate_message("/joint_commands", got_c) == []
    if bad:  # JSON has no NaN: null, the one documented departure from the schema
        assert got["q"][2] is None and got["dq"][0] is None and got["tau"][10] is None
        assert len(validate_message("/joint_states", got)) == 3


def test_wrong_joint_count_is_rejected() -> None:
    enc = msg.FastEncoder(["a", "b"])
    with pytest.raises(InvalidInputError, match="3 values for 2 joints"):
        enc.joint_state(JointState(0.0, np.zeros(3), np.zeros(2), np.zeros(2)), 0)


def test_quaternion_from_matrix_matches_scipy(rng: np.random.Generator) -> None:
    from scipy.spatial.transform import Rotation

    for R in Rotation.random(200, random_state=7).as_matrix():
        expected = Rotation.from_matrix(R).as_quat()
        expected *= np.sign(expected[3])
        np.testing.assert_allclose(msg.quaternion_from_matrix(R), expected, atol=1e-12)


def test_topic_names() -> None:
    assert tool_pose_topic("right") == "/right/tool_pose"
    assert object_pose_topic("steak_1") == "/objects/steak_1/pose"
    with pytest.raises(UnknownNameError, match="did you mean 'left'"):
        tool_pose_topic("lefft")
    with pytest.raises(InvalidInputError):
        object_pose_topic("a/b")
    with pytest.raises(UnknownNameError):
        channel_for_topic("/objects/pose")
    with pytest.raises(UnknownNameError, match="step_started"):
        EventKind.parse("step_begun")


def test_docs_list_every_channel_and_field() -> None:
    text = DOCS.read_text(encoding="utf-8")
    for topic, spec in CHANNELS.items():
        assert f"`{topic}`" in text, topic
        assert spec.schema_name in text, spec.schema_name
        section = text.split(f"### `{topic}`", 1)
        assert len(section) == 2, f"docs/telemetry.md has no section for {topic}"
        body = re.split(r"\n### ", section[1], maxsplit=1)[0]
        for field in spec.schema["properties"]:
            assert f"`{field}`" in body, (topic, field)
    for kind in EventKind:
        assert f"`{kind.value}`" in text, kind
