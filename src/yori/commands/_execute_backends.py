"""Backends for ``yori-cli execute``: the MuJoCo kitchen, or BEAR buses (real or emulated).

A registry (name -> factory), not an if/elif chain. The emulated BEAR path runs the same kitchen
scene behind the firmware models, so a dish runs over the full hardware code path (frames,
driver, fault checks) without hardware. ``--inject`` arms a fault on the emulated bus for safety
drills: ``silent:<bear id>@<t>`` (the node stops answering at t s for 50 ms), ``drop:<p>`` (each
frame is lost with probability p), ``busoff@<n>`` (the bus controller goes bus-off for n frames).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["BACKENDS", "make_backend", "parse_injection"]


def parse_injection(spec: str) -> tuple[str, Any]:
    """``silent:4@1.5`` -> ('left', FaultInjector(...)) for the bus that carries the node."""
    from yori.hardware.bear.emulator_bus import FaultInjector
    from yori.hardware.bear.topology import default_topology

    try:
        if spec.startswith("silent:"):
            node_text, at_text = spec.removeprefix("silent:").split("@")
            node, at = int(node_text), float(at_text)
            bus = next(
                b.name for b in default_topology(None, (None, None, None)) if node in b.bear_ids
            )
            return bus, FaultInjector(silent={node: (at, at + 0.05)})
        if spec.startswith("drop:"):
            return "*", FaultInjector(seed=1, drop_probability=float(spec.removeprefix("drop:")))
        if spec.startswith("busoff@"):
            return "left", FaultInjector(bus_off_frames=int(spec.removeprefix("busoff@")))
    except (ValueError, StopIteration):
        pass
    raise InvalidInputError(
        f"--inject {spec!r}: expected silent:<bear id 1-11>@<seconds>, drop:<probability> or busoff@<frames>"
    )


def _sim(args: argparse.Namespace, cell: Any) -> Any:
    from yori.hardware.sim import MujocoBackend, SimOptions

    if args.inject:
        raise InvalidInputError(
            "--inject drills the emulated BEAR bus: use --backend bear --emulate"
        )
    return MujocoBackend(SimOptions(scene=cell.scene()))


def _bear(args: argparse.Namespace, cell: Any) -> Any:
    from yori.hardware.bear.backend import BearBackend
    from yori.hardware.bear.topology import default_topology

    if not args.emulate:
        if args.inject:
            raise InvalidInputError(
                "--inject needs --emulate (faults are injected into the emulator)"
            )
        channels = args.channel.split(",")
        return BearBackend(buses=default_topology(args.interface, channels))
    from yori.hardware.sim import MujocoBackend, SimOptions

    injectors: dict[str, Any] = {}
    for spec in args.inject or ():
        bus, injector = parse_injection(spec)
        for name in ("waist", "left", "right") if bus == "*" else (bus,):
            injectors[name] = injector
    plant = MujocoBackend(SimOptions(scene=cell.scene()))
    return BearBackend(emulate=True, plant=plant, injectors=injectors)


BACKENDS: dict[str, Callable[[argparse.Namespace, Any], Any]] = {"sim": _sim, "bear": _bear}


def make_backend(args: argparse.Namespace, cell: Any) -> Any:
    return BACKENDS[args.backend](args, cell)
