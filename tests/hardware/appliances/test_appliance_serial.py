"""The pyserial transport, on pyserial's loopback URL (no hardware)."""

from __future__ import annotations

import pytest

from yori.hardware.appliances.device import ApplianceDevice
from yori.hardware.appliances.fault import FaultKind
from yori.hardware.appliances.manager import ApplianceManager
from yori.hardware.appliances.protocol import Frame, FrameDecoder, Opcode, encode_frame
from yori.hardware.appliances.transport import SerialTransport, TransportError

pytest.importorskip("serial")


def test_loopback_carries_frames_byte_for_byte() -> None:
    with SerialTransport("loop://") as bus:
        wire = encode_frame(Frame(6, 1, Opcode.PING))
        bus.write(wire)
        got = b""
        for _ in range(10):
            got += bus.read(0.05)
            if len(got) >= len(wire):
                break
        assert got == wire
        assert bus.read(0.01) == b""


def test_own_echo_is_not_a_reply_and_silence_is_a_fault() -> None:
    # On loop:// the host hears its own request back (as on an echoing RS-485 adapter):
    # the manager must not take it for the module's answer.
    transport = SerialTransport("loop://")
    manager = ApplianceManager(
        transport, [ApplianceDevice("deep_fryer", "deep_fryer", 6)], timeout=0.005, retries=1
    )
    faults = manager.open()
    assert [f.kind for f in faults] == [FaultKind.NO_REPLY]
    assert "2 attempts" in faults[0].message
    manager.close()


def test_unopened_and_missing_ports_fail_clearly() -> None:
    with pytest.raises(TransportError, match="not open"):
        SerialTransport("loop://").write(b"\x00")
    with pytest.raises(TransportError, match="/dev/yori-no-such-port"):
        SerialTransport("/dev/yori-no-such-port").open()


def test_decoder_reads_what_the_loopback_returns() -> None:
    with SerialTransport("loop://", baudrate=1_000_000) as bus:
        frames = [Frame(i, i, Opcode.STATUS) for i in range(1, 6)]
        bus.write(b"".join(encode_frame(f) for f in frames))
        decoder = FrameDecoder()
        got: list[Frame] = []
        for _ in range(20):
            got += decoder.feed(bus.read(0.02))
            if len(got) == len(frames):
                break
        assert got == frames
