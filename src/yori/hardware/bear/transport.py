"""Frame transports: the seam between the BEAR driver and a CAN bus.

The driver only sees :class:`FrameTransport` (send a :class:`CanFrame`, receive an
:class:`RxFrame`, report :class:`TransportHealth`). :class:`CanTransport` runs on any python-can
interface (socketcan, pcan, kvaser, virtual, udp_multicast, or a ``can.BusABC`` you pass in,
such as the emulator's synchronous bus). New transports register a factory by name with
:func:`register_transport`.
"""

from __future__ import annotations

import abc
import queue
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from yori._optional import require
from yori.exceptions import HardwareError, UnknownNameError
from yori.hardware.bear.can_frames import CanFrame, pad_fd

__all__ = [
    "CanTransport",
    "FrameTransport",
    "RxFrame",
    "TransportError",
    "TransportHealth",
    "make_transport",
    "register_transport",
]


class TransportError(HardwareError):
    """Sending or receiving failed (bus-off, interface gone, ...)."""


@dataclass(frozen=True)
class RxFrame:
    """A received frame; ``is_error_frame`` marks a CAN error frame (no payload meaning)."""

    arbitration_id: int
    data: bytes
    is_error_frame: bool = False
    timestamp: float = 0.0


@dataclass(frozen=True)
class TransportHealth:
    """What the transport knows about the bus itself."""

    bus_state: str = "active"
    """"active", "passive" (error passive) or "bus_off"."""
    notifier_alive: bool | None = None
    """None when no Notifier is used."""
    listener_error: str | None = None
    """The first exception a Notifier listener raised, if any."""


class FrameTransport(abc.ABC):
    """Send and receive frames on one bus."""

    name: str = "transport"

    @abc.abstractmethod
    def send(self, frame: CanFrame) -> None:
        """Queue one frame for transmission; raises :class:`TransportError`."""

    @abc.abstractmethod
    def recv(self, timeout: float) -> RxFrame | None:
        """The next received frame, or None after ``timeout`` seconds."""

    def health(self) -> TransportHealth:
        """Bus state and receive-thread health."""
        return TransportHealth()

    def close(self) -> None:  # noqa: B027 - optional hook
        """Release the bus. Idempotent."""


class _QueueListener:
    """Notifier listener that queues frames and records listener errors."""

    def __init__(self) -> None:
        self.queue: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self.error: BaseException | None = None

    def __call__(self, msg: Any) -> None:
        self.queue.put(msg)

    def on_error(self, exc: Exception) -> None:
        if self.error is None:
            self.error = exc


class CanTransport(FrameTransport):
    """A python-can bus, opened from configuration or passed in.

    ``use_notifier`` reads through a ``can.Notifier`` thread (needed when other listeners such
    as loggers share the bus); its health is reported so a dead thread or a raising listener
    becomes a driver fault instead of silence.
    """

    def __init__(
        self,
        bus: Any = None,
        *,
        interface: str | None = None,
        channel: str | int | None = None,
        fd: bool = True,
        use_notifier: bool = False,
        listeners: Iterable[Any] = (),
        name: str = "can",
        **bus_kwargs: Any,
    ) -> None:
        self.name = name
        self._bus = bus
        self._owns_bus = bus is None
        self._interface = interface
        self._channel = channel
        self._fd = fd
        self._bus_kwargs = bus_kwargs
        self._use_notifier = use_notifier
        self._extra_listeners = list(listeners)
        self._listener: _QueueListener | None = None
        self._notifier: Any = None
        self._lock = threading.Lock()
        self._can: Any = None

    @property
    def bus(self) -> Any:
        """The python-can bus (opened on first use)."""
        self.open()
        return self._bus

    def open(self) -> None:
        """Open the bus and start the Notifier if configured. Idempotent."""
        if self._can is not None:
            return
        self._can = require("can")
        if self._bus is None:
            try:
                self._bus = self._can.Bus(
                    interface=self._interface,
                    channel=self._channel,
                    fd=self._fd,
                    **self._bus_kwargs,
                )
            except (self._can.CanError, ValueError, OSError) as exc:
                raise TransportError(
                    f"cannot open CAN interface {self._interface!r} channel {self._channel!r}: "
                    f"{exc}"
                ) from exc
        if self._use_notifier:
            self._listener = _QueueListener()
            self._notifier = self._can.Notifier(
                self._bus, [self._listener, *self._extra_listeners], timeout=0.01
            )

    def add_listener(self, listener: Any) -> None:
        """Attach another Notifier listener (e.g. a logger)."""
        self.open()
        if self._notifier is None:
            raise TransportError("add_listener needs use_notifier=True")
        self._notifier.add_listener(listener)

    def send(self, frame: CanFrame) -> None:
        self.open()
        fd = frame.is_fd and self._fd
        data = pad_fd(frame.data) if fd else frame.data
        msg = self._can.Message(
            arbitration_id=frame.arbitration_id,
            data=data,
            is_extended_id=False,
            is_fd=fd,
            bitrate_switch=fd,
        )
        try:
            self._bus.send(msg, timeout=0.001)
        except self._can.CanError as exc:
            raise TransportError(
                f"{self.name}: send failed ({self.health().bus_state}): {exc}"
            ) from exc

    def recv(self, timeout: float) -> RxFrame | None:
        self.open()
        if self._listener is not None:
            try:
                msg = (
                    self._listener.queue.get(timeout=timeout)
                    if timeout > 0
                    else (self._listener.queue.get_nowait())
                )
            except queue.Empty:
                return None
        else:
            try:
                msg = self._bus.recv(timeout)
            except self._can.CanError as exc:
                raise TransportError(f"{self.name}: receive failed: {exc}") from exc
        if msg is None:
            return None
        return RxFrame(msg.arbitration_id, bytes(msg.data), bool(msg.is_error_frame), msg.timestamp)

    def health(self) -> TransportHealth:
        if self._can is None:
            return TransportHealth()
        state = self._bus.state
        names = {self._can.BusState.ACTIVE: "active", self._can.BusState.PASSIVE: "passive"}
        bus_state = names.get(state, "bus_off")
        if self._notifier is None:
            return TransportHealth(bus_state)
        alive = not self._notifier.stopped and all(
            t.is_alive() for t in self._notifier._readers if isinstance(t, threading.Thread)
        )
        err = self._listener.error if self._listener else None
        err = err or self._notifier.exception
        return TransportHealth(bus_state, alive, None if err is None else repr(err))

    def close(self) -> None:
        with self._lock:
            if self._notifier is not None:
                self._notifier.stop()
                self._notifier = None
            if self._bus is not None and self._owns_bus:
                self._bus.shutdown()
            self._can = None


TransportFactory = Callable[..., FrameTransport]
_FACTORIES: dict[str, TransportFactory] = {"can": CanTransport}


def register_transport(name: str, factory: TransportFactory) -> None:
    """Make ``make_transport(name, ...)`` build transports with ``factory``."""
    _FACTORIES[name] = factory


def make_transport(kind: str, **kwargs: Any) -> FrameTransport:
    """Build a transport by registered name (``"can"`` and whatever was registered)."""
    try:
        factory = _FACTORIES[kind]
    except KeyError:
        raise UnknownNameError("BEAR transport", kind, _FACTORIES) from None
    return factory(**kwargs)
