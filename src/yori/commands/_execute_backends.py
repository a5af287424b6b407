"""Backends for ``yori-cli execute``: the MuJoCo kitchen, or BEAR buses (real or emulated).

A registry (name -> factory), not an if/elif chain. The emulated BEAR path runs the same kitchen
scene behind the firmware models, so a dish runs over the full hardware code path (frames,
driver, fault checks) without hardware. ``--inject`` arms a fault on the emulated bus for safety
drills: ``silent:<bear id>@<t>`` (the node neither hears nor answers for 50 ms from t s: more
than the 3-tick reply timeout, so its bus faults), ``drop:<p>`` (each frame on every bus is lost
with probability 0 < p <= 1), ``busoff@<n>`` (the left arm's bus controller is bus-off for the
next n >= 1 transmit attempts). Every drill is checked before anything is planned
(:func:`parse_drills`): one that could never fire is a usage error, and two drills of one kind on
one bus are refused rather than one silently replacing the other. After the run,
:func:`drill_report` says whether each drill fired, and if not, why.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from yori.exceptions import InvalidInputError, YoriError

__all__ = [
    "BACKENDS",
    "Drill",
    "check_backend_options",
    "drill_report",
    "make_backend",
    "stop_after_startup_fault",
]

SILENT_SPAN = 0.05
"""Seconds a ``silent`` node stays quiet."""
_BUSES = ("waist", "left", "right")
_USAGE = (
    "expected silent:<bear id 1-11>@<seconds> (seconds >= 0), drop:<probability> "
    "(0 < p <= 1) or busoff@<frames> (frames >= 1)"
)


@dataclass
class Drill:
    """One parsed ``--inject`` value: which buses, and the injector fields it sets."""

    spec: str
    kind: str
    buses: tuple[str, ...]
    fields: dict[str, Any]
    at: float = 0.0
    """Emulated time the drill fires (``silent``); 0 for the others."""
    injectors: list[Any] = field(default_factory=list)


def _bus_of(node: int) -> str:
    from yori.hardware.bear.topology import default_topology

    for bus in default_topology(None, (None, None, None)):
        if node in bus.bear_ids:
            return bus.name
    raise ValueError(node)


def parse_drill(spec: str) -> Drill:
    """``silent:4@1.5`` -> Drill('silent', ('left',), {'silent': {4: (1.5, 1.55)}}); see module."""
    try:
        if spec.startswith("silent:"):
            node_text, _, at_text = spec.removeprefix("silent:").partition("@")
            node, at = int(node_text), float(at_text)
            if not math.isfinite(at) or at < 0:
                raise InvalidInputError(
                    f"--inject {spec!r}: the time must be a finite number of seconds >= 0"
                )
            fields = {"silent": {node: (at, at + SILENT_SPAN)}}
            return Drill(spec, "silent", (_bus_of(node),), fields, at)
        if spec.startswith("drop:"):
            p = float(spec.removeprefix("drop:"))
            if not 0.0 < p <= 1.0:  # also NaN
                raise InvalidInputError(
                    f"--inject {spec!r}: the probability must be within (0, 1] "
                    "(0 would never drop a frame)"
                )
            return Drill(spec, "drop", _BUSES, {"drop_probability": p, "seed": 1})
        if spec.startswith("busoff@"):
            frames = int(spec.removeprefix("busoff@"))
            if frames < 1:
                raise InvalidInputError(
                    f"--inject {spec!r}: the bus must stay off for at least 1 frame"
                )
            return Drill(spec, "busoff", ("left",), {"bus_off_frames": frames})
    except (ValueError, StopIteration):
        pass
    raise InvalidInputError(f"--inject {spec!r}: {_USAGE}")


def parse_drills(specs: Sequence[str]) -> list[Drill]:
    """Every ``--inject`` value, checked; two drills setting one field of one bus are refused."""
    drills = [parse_drill(s) for s in specs]
    owner: dict[tuple[str, str], str] = {}
    for d in drills:
        for bus in d.buses:
            for name, value in d.fields.items():
                keys = [f"{name}:{k}" for k in value] if isinstance(value, dict) else [name]
                for key in keys:
                    if (bus, key) in owner and name != "seed":
                        raise InvalidInputError(
                            f"--inject {d.spec!r} and {owner[bus, key]!r} both set "
                            f"{name.replace('_', ' ')} on the {bus} bus; give one of them"
                        )
                    owner[bus, key] = d.spec
    return drills


def check_backend_options(args: argparse.Namespace) -> list[Drill]:
    """Everything about the backend options that can be checked before planning."""
    drills = parse_drills(args.inject or ())
    if drills and args.backend != "bear":
        raise InvalidInputError(
            "--inject drills the emulated BEAR bus: use --backend bear --emulate"
        )
    if drills and not args.emulate:
        raise InvalidInputError("--inject needs --emulate (faults are injected into the emulator)")
    if args.emulate and args.backend != "bear":
        raise InvalidInputError("--emulate emulates BEAR actuators: use it with --backend bear")
    if args.backend == "bear" and not args.emulate and len(args.channel.split(",")) != 3:
        raise InvalidInputError(
            f"--channel {args.channel!r}: give three bus channels, waist,left,right"
        )
    return drills


def _injectors(drills: Sequence[Drill]) -> dict[str, Any]:
    """One counting injector per drilled bus, the drills' fields merged."""
    from yori.hardware.bear.emulator_bus import FaultInjector

    class CountingInjector(FaultInjector):  # type: ignore[misc]
        """Counts the frames it dropped (a drill must say whether it fired)."""

        dropped = 0

        def lost(self) -> bool:
            gone = bool(super().lost())
            self.dropped += gone
            return gone

    merged: dict[str, dict[str, Any]] = {}
    for d in drills:
        for bus in d.buses:
            fields = merged.setdefault(bus, {})
            for name, value in d.fields.items():
                if isinstance(value, dict):
                    fields.setdefault(name, {}).update(value)
                else:
                    fields[name] = value
    injectors = {bus: CountingInjector(**fields) for bus, fields in merged.items()}
    for d in drills:
        d.injectors = [injectors[b] for b in d.buses]
    return injectors


def drill_report(drills: Sequence[Drill], duration: float) -> list[dict[str, Any]]:
    """Whether each drill fired; ``reason`` says why one did not."""
    out = []
    for d in drills:
        reason = ""
        if d.kind == "silent":
            fired = duration >= d.at
            if not fired:
                reason = f"the run ended at {duration:.3f} s, before t = {d.at:g} s"
        elif d.kind == "drop":
            dropped = sum(getattr(i, "dropped", 0) for i in d.injectors)
            fired = dropped > 0
            reason = f"{dropped} frame(s) dropped" if fired else "no frame was dropped"
        else:
            left = sum(i.bus_off_frames for i in d.injectors)
            fired = left < d.fields["bus_off_frames"]
            reason = "" if fired else "the bus sent no frame after the drill was armed"
        out.append({"drill": d.spec, "fired": fired, "reason": reason})
    return out


def _sim(args: argparse.Namespace, cell: Any, drills: Sequence[Drill]) -> Any:
    from yori.hardware.sim import MujocoBackend, SimOptions

    return MujocoBackend(SimOptions(scene=cell.scene()))


def _bear(args: argparse.Namespace, cell: Any, drills: Sequence[Drill]) -> Any:
    from yori.hardware.bear.backend import BearBackend
    from yori.hardware.bear.topology import default_topology

    class RecordedBearBackend(BearBackend):  # type: ignore[misc]
        """Records each bus's status changes (running, damping, disabled) for the run report."""

        def __init__(self, *a: Any, **kw: Any) -> None:
            super().__init__(*a, **kw)
            self.trail: dict[str, list[str]] = {}

        def note(self) -> None:
            for d in self.drivers:
                seen = self.trail.setdefault(d.name, [])
                if not seen or seen[-1] != d.status.value:
                    seen.append(d.status.value)

        def connect(self) -> None:
            try:
                super().connect()
            finally:
                self.note()

        def write_command(self, command: Any) -> None:
            super().write_command(command)
            self.note()

        def close(self) -> None:
            self.note()
            super().close()

    if not args.emulate:
        channels = args.channel.split(",")
        return RecordedBearBackend(buses=default_topology(args.interface, channels))
    from yori.hardware.sim import MujocoBackend, SimOptions

    plant = MujocoBackend(SimOptions(scene=cell.scene()))
    return RecordedBearBackend(emulate=True, plant=plant, injectors=_injectors(drills))


BACKENDS: dict[str, Callable[[argparse.Namespace, Any, Sequence[Drill]], Any]] = {
    "sim": _sim,
    "bear": _bear,
}


def make_backend(args: argparse.Namespace, cell: Any, drills: Sequence[Drill] = ()) -> Any:
    return BACKENDS[args.backend](args, cell, drills)


def bus_report(backend: Any) -> dict[str, Any]:
    """Each BEAR bus's status trail (``running``, ``damping``, ``disabled``) and, emulated,
    each node's final torque_enable (for the run report)."""
    trail = getattr(backend, "trail", None)
    if not trail:
        return {}
    out: dict[str, Any] = {}
    robot = getattr(backend, "robot", None)
    for bus in getattr(backend, "buses", ()):
        seen = trail.get(bus.name, [])
        entry: dict[str, Any] = {"status": seen[-1] if seen else "unknown", "trail": seen}
        if robot is not None:
            entry["torque_enable"] = {
                str(i): robot.firmware(i).torque_enable.name.lower() for i in bus.bear_ids
            }
        out[bus.name] = entry
    return out


def stop_after_startup_fault(backend: Any, reason: str) -> None:
    """A bus that failed to start leaves the others enabled: damp and disable those too."""
    drivers = getattr(backend, "drivers", None)
    if not drivers:
        return
    import logging

    import numpy as np

    from yori.hardware.bear.driver import BusStatus

    why = f"start-up fault: {reason}"
    try:
        for d in drivers:
            d.safe_stop(why)
        for _ in range(2 * backend.limits.damping_ticks + 10):  # tick each bus until torque off
            live = [d for d in drivers if d.status is not BusStatus.DISABLED]
            if not live:
                break
            for d in live:
                try:
                    d.send(np.zeros(len(d.nodes)))
                    d.collect()
                except YoriError as exc:  # the faulted bus may refuse frames; tick the others
                    logging.getLogger(__name__).warning("%s: %s", d.name, exc)
            if hasattr(backend, "note"):
                backend.note()
    finally:
        backend.close()
