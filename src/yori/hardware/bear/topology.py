"""Which BEAR ids sit on which bus, and where each bus is plugged in.

Default (REFERENCE.md: 11 actuators at 1 kHz do not fit on one classic CAN bus, and need about
1.5 CAN-FD buses): one CAN-FD bus for the waist, one per arm.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["BusConfig", "default_topology", "validate_topology"]


@dataclass(frozen=True)
class BusConfig:
    """One bus: its name, the BEAR ids on it, and the python-can interface/channel."""

    name: str
    bear_ids: tuple[int, ...]
    interface: str | None = None
    """Any python-can interface name (socketcan, pcan, kvaser, virtual, udp_multicast, ...)."""
    channel: str | int | None = None
    use_notifier: bool = False
    """Read through a ``can.Notifier`` (when loggers share the bus)."""
    options: Mapping[str, Any] = field(default_factory=dict)
    """Extra ``can.Bus`` keyword arguments (bitrate, data_bitrate, ...)."""


def default_topology(
    interface: str | None = "socketcan",
    channels: Sequence[str | int | None] = ("can0", "can1", "can2"),
) -> tuple[BusConfig, ...]:
    """waist (id 1), left arm (ids 2-6), right arm (ids 7-11), on ``channels`` in that order."""
    if len(channels) != 3:
        raise InvalidInputError(f"the default topology needs 3 channels, got {len(channels)}")
    groups = (("waist", (1,)), ("left", (2, 3, 4, 5, 6)), ("right", (7, 8, 9, 10, 11)))
    return tuple(
        BusConfig(name, ids, interface, ch)
        for (name, ids), ch in zip(groups, channels, strict=True)
    )


def validate_topology(buses: Sequence[BusConfig], bear_ids: Sequence[int]) -> None:
    """Every joint's id on exactly one bus, no unknown ids, unique bus names."""
    names = [b.name for b in buses]
    if len(set(names)) != len(names):
        raise InvalidInputError(f"bus names must be unique: {names}")
    placed = [i for b in buses for i in b.bear_ids]
    dup = sorted({i for i in placed if placed.count(i) > 1})
    if dup:
        raise InvalidInputError(f"BEAR ids on more than one bus: {dup}")
    missing = sorted(set(bear_ids) - set(placed))
    extra = sorted(set(placed) - set(bear_ids))
    if missing or extra:
        raise InvalidInputError(
            f"topology does not match the joints: missing {missing}, unknown {extra}"
        )
