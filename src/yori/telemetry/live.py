"""`LiveView`: a run's log channels served over Foxglove's WebSocket protocol while it runs.

``yori-cli execute ... --live [--port N]`` starts Foxglove's own server (``foxglove-sdk``,
``foxglove.start_server``) on localhost and mirrors every message the run log writes to it, on
the same topics with the same schemas and encodings, so Foxglove (Open connection > Foxglove
WebSocket, ``ws://localhost:8765``) shows the robot cook as it happens. The server has its
own SDK context: nothing else the process logs through the SDK reaches it.
"""

from __future__ import annotations

from typing import Any

from yori._optional import require

__all__ = ["LiveView"]


class LiveView:
    """A Foxglove WebSocket server and one SDK channel per mirrored topic."""

    def __init__(self, port: int = 8765, host: str = "127.0.0.1") -> None:
        fox = require("foxglove")
        self._fox = fox
        self._context = fox.Context()
        self._server = fox.start_server(name="yori", host=host, port=port, context=self._context)
        self._channels: dict[str, Any] = {}

    @property
    def port(self) -> int:
        """The port the server listens on (the one asked for, or the OS's for 0)."""
        return int(self._server.port)

    def publish(self, topic: str, spec: tuple[str, str, bytes, str], data: bytes, ns: int) -> None:
        """One message; ``spec`` is the channel's (schema name, schema encoding, schema data,
        message encoding), as in the MCAP file."""
        channel = self._channels.get(topic)
        if channel is None:
            name, encoding, schema, message_encoding = spec
            # a schemaless channel (the joint blocks) is advertised by its encoding's name
            fox_schema = self._fox.Schema(
                name=name or message_encoding, encoding=encoding, data=schema
            )
            channel = self._fox.Channel(
                topic, schema=fox_schema, message_encoding=message_encoding, context=self._context
            )
            self._channels[topic] = channel
        channel.log(data, log_time=ns)

    def close(self) -> None:
        self._server.stop()
