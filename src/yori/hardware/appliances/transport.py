"""The byte pipe under the appliance manager: :class:`Transport` and :class:`SerialTransport`.

A transport moves bytes; framing, matching and retries live in the manager. ``now()`` is the
clock timeouts are measured on (wall clock for real buses, virtual time for the simulated one),
so the same manager code is deterministic in tests.
"""

from __future__ import annotations

import abc
import time
from types import TracebackType
from typing import Any

from yori._optional import require
from yori.exceptions import HardwareError

__all__ = ["SerialTransport", "Transport", "TransportError"]


class TransportError(HardwareError):
    """The bus device cannot be opened, read or written."""


class Transport(abc.ABC):
    """A half-duplex byte bus shared by every module."""

    def open(self) -> None:  # noqa: B027 - optional hook
        """Acquire the device (idempotent). Constructors never do I/O."""

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the device (idempotent)."""

    @abc.abstractmethod
    def write(self, data: bytes) -> None:
        """Send ``data`` on the bus."""

    @abc.abstractmethod
    def read(self, timeout: float) -> bytes:
        """Wait up to ``timeout`` seconds for bytes; return what arrived (``b""`` if none)."""

    def now(self) -> float:
        """Seconds on the clock that timeouts use."""
        return time.monotonic()

    def __enter__(self) -> Transport:
        self.open()
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


class SerialTransport(Transport):
    """The USB/RS-485 serial bus of the real kitchen, through pyserial.

    ``port`` is a device (``/dev/ttyUSB0``, ``COM3``) or any pyserial URL (``loop://`` for a
    loopback, ``socket://host:port``, ``rfc2217://...``).
    """

    def __init__(self, port: str, baudrate: int = 115200) -> None:
        self.port = port
        self.baudrate = baudrate
        self._serial: Any = None

    def open(self) -> None:
        if self._serial is not None:
            return
        serial = require("serial")
        try:
            self._serial = serial.serial_for_url(self.port, baudrate=self.baudrate, timeout=0.0)
        except (serial.SerialException, ValueError, OSError) as exc:
            raise TransportError(f"cannot open appliance bus {self.port!r}: {exc}") from exc

    def close(self) -> None:
        if self._serial is not None:
            self._serial.close()
            self._serial = None

    def _port(self) -> Any:
        if self._serial is None:
            raise TransportError(f"appliance bus {self.port!r} is not open (call open())")
        return self._serial

    def write(self, data: bytes) -> None:
        port = self._port()
        try:
            port.reset_input_buffer()  # a late reply to an earlier request is stale now
            port.write(data)
            port.flush()
        except OSError as exc:
            raise TransportError(f"write to {self.port!r} failed: {exc}") from exc

    def read(self, timeout: float) -> bytes:
        port = self._port()
        try:
            port.timeout = max(timeout, 0.0)
            first = bytes(port.read(1))
            if not first:
                return b""
            port.timeout = 0.0
            return first + bytes(port.read(port.in_waiting or 0))
        except OSError as exc:
            raise TransportError(f"read from {self.port!r} failed: {exc}") from exc
