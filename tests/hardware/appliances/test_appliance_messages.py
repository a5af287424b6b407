"""Payload codecs against the catalog: commands, status, ping, NACK."""

from __future__ import annotations

import math
import struct

import pytest

from yori.hardware.appliances.catalog import SPICES, ApplianceCommandError, appliance_type
from yori.hardware.appliances.messages import (
    TYPE_CODES,
    PayloadError,
    decode_command,
    decode_nack,
    decode_ping_reply,
    decode_status,
    encode_command,
    encode_nack,
    encode_ping_reply,
    encode_status,
)
from yori.hardware.appliances.protocol import NackReason, Opcode
from yori.hardware.appliances.status import ModuleError


def test_command_payload_golden() -> None:
    # rotating_pot.spin is command 0: f32 speed (60 rpm = 2 pi rad/s), f32 duration
    payload = encode_command("rotating_pot", "spin", {"speed": 2 * math.pi, "duration": 30.0})
    assert payload.hex(" ") == "00 db 0f c9 40 00 00 f0 41"
    # spice_dispenser.dispense: the choice travels as its index
    payload = encode_command("spice_dispenser", "dispense", {"spice": "paprika", "amount": 0.002})
    assert payload == b"\x00" + struct.pack("<2f", 2.0, 0.002)


def test_command_round_trip_every_command_with_defaults() -> None:
    for type_name in TYPE_CODES:
        kind = appliance_type(type_name)
        for name, spec in kind.commands.items():
            values = {p: s.default for p, s in spec.params.items() if s.default is not None}
            values.update({p: s.choices[-1] for p, s in spec.params.items() if s.choices})
            values.update(
                {p: s.maximum for p, s in spec.params.items() if s.required and not s.choices}
            )
            got_name, got = decode_command(type_name, encode_command(type_name, name, values))
            assert got_name == name
            for key, value in values.items():
                if isinstance(value, str):
                    assert got[key] == value
                else:
                    assert got[key] == pytest.approx(value, rel=1e-6)


def test_f32_rounding_at_a_limit_is_accepted_and_clamped() -> None:
    amount = appliance_type("spice_dispenser").command("dispense").params["amount"]
    assert amount.maximum is not None
    assert struct.unpack("<f", struct.pack("<f", amount.maximum))[0] > amount.maximum
    payload = encode_command("spice_dispenser", "dispense", {"spice": "salt", "amount": 0.05})
    _, params = decode_command("spice_dispenser", payload)
    assert params["amount"] == amount.maximum


def test_encode_validates() -> None:
    with pytest.raises(ApplianceCommandError, match=r"20 degC\.\.200 degC"):
        encode_command("deep_fryer", "heat", {"setpoint": 500.0})


@pytest.mark.parametrize(
    ("payload", "reason"),
    [
        (b"", NackReason.BAD_LENGTH),
        (b"\x09", NackReason.UNKNOWN_COMMAND),
        (b"\x00\x00", NackReason.BAD_LENGTH),
        (b"\x00" + struct.pack("<f", 600.0), NackReason.OUT_OF_RANGE),
        (b"\x00" + struct.pack("<f", float("nan")), NackReason.OUT_OF_RANGE),
    ],
)
def test_firmware_side_decode_rejects(payload: bytes, reason: NackReason) -> None:
    with pytest.raises(PayloadError) as err:
        decode_command("deep_fryer", payload)
    assert err.value.reason is reason


def test_bad_choice_index_names_the_parameter() -> None:
    payload = b"\x00" + struct.pack("<2f", float(len(SPICES)), 0.002)
    with pytest.raises(PayloadError) as err:
        decode_command("spice_dispenser", payload)
    assert err.value.reason is NackReason.OUT_OF_RANGE
    assert err.value.detail == 0


def test_status_round_trip_and_error_bit7() -> None:
    values = {"position": 2.0, "moving": False, "plate_present": True, "ready": True}
    payload = encode_status("dish_trolley", ModuleError.MOTOR, values)
    assert payload[0] == 0x84  # MOTOR | ANY
    assert payload[1:] == struct.pack("<4f", 2.0, 0.0, 1.0, 1.0)
    error, got = decode_status("dish_trolley", payload)
    assert error == ModuleError.MOTOR | ModuleError.ANY
    assert got == values
    assert error.describe() == "motor"


def test_status_length_checked() -> None:
    with pytest.raises(PayloadError, match="expected 4 f32"):
        decode_status("dish_trolley", b"\x00" + bytes(12))


def test_ping_and_nack() -> None:
    assert decode_ping_reply(encode_ping_reply("deep_fryer")) == (TYPE_CODES["deep_fryer"], 1)
    nack = decode_nack(encode_nack(Opcode.COMMAND, NackReason.REFUSED, text="not enough salt"))
    assert (nack.opcode, nack.reason, nack.detail, nack.text) == (
        3,
        NackReason.REFUSED,
        0xFF,
        "not enough salt",
    )
    with pytest.raises(PayloadError):
        decode_nack(b"\x03\x63\x00")
