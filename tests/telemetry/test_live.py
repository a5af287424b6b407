"""``--live``: the run log's channels are advertised over Foxglove's WebSocket protocol."""

from __future__ import annotations

import asyncio
import json
from pathlib import Path

import numpy as np
import pytest

from yori.hardware.backend import JointState
from yori.telemetry import RunLog

websockets = pytest.importorskip("websockets")
pytest.importorskip("foxglove")


async def _advertised(port: int) -> set[str]:
    """Connect as Foxglove does and collect the advertised topics."""
    topics: set[str] = set()
    uri = f"ws://127.0.0.1:{port}"
    async with websockets.connect(uri, subprotocols=["foxglove.sdk.v1"]) as ws:
        for _ in range(20):
            try:
                raw = await asyncio.wait_for(ws.recv(), timeout=5)
            except TimeoutError:
                break
            if isinstance(raw, str):
                msg = json.loads(raw)
                if msg.get("op") == "advertise":
                    topics |= {c["topic"] for c in msg["channels"]}
                    if "/joint_states/block" in topics:
                        break
    return topics


def test_live_view_advertises_the_log_channels(tmp_path: Path) -> None:
    from yori.telemetry.live import LiveView

    live = LiveView(port=0)  # any free port
    try:
        assert live.port > 0
        with RunLog(tmp_path / "live.mcap", ("a", "b"), start_ns=0, live=live) as log:
            log.event("run_started", 0.0)
            for k in range(60):
                z = np.full(2, k * 1e-3)
                log.joint_state(JointState(k * 1e-3, z, z, z))
            topics = asyncio.run(_advertised(live.port))
    finally:
        live.close()
    assert {"/events", "/joint_states", "/joint_states/block"} <= topics
