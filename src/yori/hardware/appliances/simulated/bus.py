"""The in-process simulated appliance bus: :class:`SimulatedBus`, a :class:`Transport`.

Host bytes are decoded into frames and handed to every module on the bus; the addressed
module's reply bytes are queued for the host's next ``read``. The bus keeps virtual time:
``advance(dt)`` steps every module's physics, and a ``read`` that finds nothing waits its
whole timeout in virtual time (the modules keep cooking meanwhile), so timeouts, retries and
faults are deterministic and instant in tests.

Fault injection: ``loss`` drops each request and each reply with that probability,
``corruption`` flips one byte of a reply (the CRC catches it), ``module.online = False``
silences a module, and two modules with one ID garble each other's replies (a collision).
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Iterator

from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.appliances.protocol import FrameDecoder, encode_frame
from yori.hardware.appliances.simulated.module import SIMULATED_MODULES, SimulatedModule
from yori.hardware.appliances.transport import Transport

__all__ = ["BusStats", "SimulatedBus"]


def _id(module: SimulatedModule) -> int:
    return module.module_id


class BusStats:
    """Counters of what happened on the simulated wire."""

    def __init__(self) -> None:
        self.requests = 0
        self.replies = 0
        self.dropped = 0
        self.corrupted = 0
        self.collisions = 0


class SimulatedBus(Transport):
    """A shared bus of :class:`SimulatedModule` objects with a virtual clock."""

    def __init__(
        self,
        modules: Iterable[SimulatedModule] = (),
        *,
        loss: float = 0.0,
        corruption: float = 0.0,
        baudrate: int | None = None,
        seed: int = 0,
    ) -> None:
        if not (0.0 <= loss < 1.0 and 0.0 <= corruption < 1.0):
            raise InvalidInputError(
                f"loss and corruption must be in [0, 1), got {loss}, {corruption}"
            )
        self.modules: list[SimulatedModule] = list(modules)
        self.loss = loss
        self.corruption = corruption
        self.baudrate = baudrate
        """Bits per second for transfer time (10 bits a byte); None is an instant wire."""
        self.stats = BusStats()
        self._time = 0.0
        self._rx = bytearray()
        self._decoder = FrameDecoder()
        self._rng = random.Random(seed)

    @classmethod
    def kitchen(cls, **options: object) -> SimulatedBus:
        """One simulated module of every catalog type at its default ID (see ``__init__``)."""
        import yori.hardware.appliances.simulated  # noqa: F401 - registers every module

        modules = sorted((factory() for factory in SIMULATED_MODULES.values()), key=_id)
        return cls(modules, **options)  # type: ignore[arg-type]

    # -- world --------------------------------------------------------------------------
    def add(self, module: SimulatedModule) -> None:
        """Put ``module`` on the bus (a duplicate ID is allowed: it models an ID conflict)."""
        self.modules.append(module)

    def module(self, key: int | str) -> SimulatedModule:
        """The (first) module with this ID or appliance type name."""
        for module in self.modules:
            if key in (module.module_id, module.type_name):
                return module
        choices = [m.type_name for m in self.modules] + [str(m.module_id) for m in self.modules]
        raise UnknownNameError("simulated module", str(key), choices)

    def __iter__(self) -> Iterator[SimulatedModule]:
        return iter(self.modules)

    def advance(self, dt: float) -> None:
        """Advance virtual time and every module's physics by ``dt`` seconds."""
        if dt <= 0.0:
            return
        for module in self.modules:
            module.advance(dt)
        self._time += dt

    def advance_to(self, t: float) -> None:
        """Advance to absolute virtual time ``t`` (no-op if already there or past it)."""
        self.advance(t - self._time)

    # -- Transport ----------------------------------------------------------------------
    def now(self) -> float:
        return self._time

    def _transfer(self, n_bytes: int) -> None:
        if self.baudrate:
            self.advance(10.0 * n_bytes / self.baudrate)

    def write(self, data: bytes) -> None:
        self._transfer(len(data))
        for frame in self._decoder.feed(data):
            self.stats.requests += 1
            if self.loss and self._rng.random() < self.loss:
                self.stats.dropped += 1
                continue
            replies = [r for r in (m.handle(frame) for m in self.modules) if r is not None]
            if not replies:
                continue
            wire = bytearray(encode_frame(replies[0]))
            if len(replies) > 1:  # two transmitters at once: the bytes collide
                self.stats.collisions += 1
                for other in replies[1:]:
                    for i, byte in enumerate(encode_frame(other)[: len(wire)]):
                        wire[i] |= byte
                wire[-1] ^= 0xFF
            if self.loss and self._rng.random() < self.loss:
                self.stats.dropped += 1
                continue
            if self.corruption and self._rng.random() < self.corruption:
                self.stats.corrupted += 1
                index = self._rng.randrange(len(wire))
                wire[index] ^= 1 << self._rng.randrange(8)
            self.stats.replies += 1
            self._transfer(len(wire))
            self._rx.extend(wire)

    def read(self, timeout: float) -> bytes:
        if self._rx:
            out = bytes(self._rx)
            self._rx.clear()
            return out
        self.advance(max(timeout, 0.0))
        return b""
