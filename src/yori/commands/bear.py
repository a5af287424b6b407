"""``yori-cli bear``: bring-up of BEAR actuators on a CAN bus (YORI CAN layout v1).

Usage::

    yori-cli bear scan    --interface socketcan --channel can1 [--ids 1-11] [--json]
    yori-cli bear ping    --interface pcan --channel PCAN_USBBUS1 --ids 2,3
    yori-cli bear read    --channel can1 --ids 2 present_position winding_temperature
    yori-cli bear write   --channel can1 --ids 2 limit_i_max 20
    yori-cli bear save    --channel can1 --ids 2
    yori-cli bear monitor --channel can1 --ids 2-6 --count 100 --period 0.1
    yori-cli bear scan --emulate            # an in-process emulator answers (ids 1-11)

Register names are BEAR's (``yori.hardware.bear.registers``), firmware aliases accepted.
Exit codes: 0 ok, 2 bad option or register, 4 node missing, write not applied, bus error.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["parse_ids", "register"]


def parse_ids(text: str) -> list[int]:
    """``"1-3,7"`` -> ``[1, 2, 3, 7]`` (ids 0..252)."""
    ids: list[int] = []
    try:
        for part in text.split(","):
            lo, _, hi = part.strip().partition("-")
            ids.extend(range(int(lo), int(hi or lo) + 1))
    except ValueError:
        raise InvalidInputError(f"--ids: expected ids like 1-5,7, got {text!r}") from None
    bad = [i for i in ids if not 0 <= i <= 252]
    if bad or not ids:
        raise InvalidInputError(f"--ids: BEAR ids are 0..252, got {text!r}")
    return ids


def register(sub: Any) -> None:
    p = sub.add_parser(
        "bear", help="BEAR actuator bring-up: scan, ping, read, write, save, monitor"
    )
    bsub = p.add_subparsers(dest="bear_command", metavar="BEAR_COMMAND")
    bsub.required = True

    def common(q: argparse.ArgumentParser, ids: str | None) -> None:
        q.add_argument("--interface", default="socketcan", help="python-can interface name")
        q.add_argument("--channel", default="can0", help="python-can channel")
        q.add_argument("--ids", default=ids, required=ids is None, help="BEAR ids, e.g. 2-6,8")
        q.add_argument("--json", action="store_true", help="print JSON")
        q.add_argument("--emulate", action="store_true", help="talk to an in-process emulator")
        q.add_argument("--timeout", type=_timeout, default=0.05, help="reply timeout, s (0-10)")

    for name, help_, func in (
        ("scan", "ping a range of ids and list who answers", _scan),
        ("ping", "ping ids; exit 4 if any is missing", _ping),
        ("save", "SAVE_CFG: store the configuration bank in flash", _save),
    ):
        q = bsub.add_parser(name, help=help_)
        common(q, "1-252" if name == "scan" else None)
        q.set_defaults(func=func)

    rd = bsub.add_parser("read", help="read registers")
    common(rd, None)
    rd.add_argument("registers", nargs="+", help="register names")
    rd.set_defaults(func=_read)

    wr = bsub.add_parser("write", help="write one register (acknowledged with the read-back)")
    common(wr, None)
    wr.add_argument("register")
    wr.add_argument("value", type=_finite, help="a finite number in the register's type")
    wr.set_defaults(func=_write)

    mon = bsub.add_parser("monitor", help="poll position, velocity, current, temperature")
    common(mon, None)
    mon.add_argument("--count", type=_count, default=1, help="samples (0: until Ctrl-C)")
    mon.add_argument(
        "--period", type=_period, default=0.1, help="seconds between samples (0 to 3600)"
    )
    mon.set_defaults(func=_monitor)


class _Session:
    """A register client on the configured bus (or an emulator), closed on exit."""

    def __init__(self, args: argparse.Namespace) -> None:
        from yori.hardware.bear.registers_io import RegisterClient
        from yori.hardware.bear.transport import CanTransport

        self.ids = parse_ids(args.ids)
        self._closers: list[Any] = []
        if args.emulate:
            from yori.hardware.bear.emulator_bus import EmulatedRobot, SyncEmulatorBus
            from yori.hardware.bear.plant import RigidJointPlant

            nodes = list(range(1, 12))
            robot = EmulatedRobot(RigidJointPlant([f"j{i}" for i in nodes]), nodes, 1.0)
            bus = SyncEmulatorBus(robot, nodes, channel="cli")
            transport = CanTransport(bus, name="emulated")
            self._closers.append(bus)
        else:
            transport = CanTransport(interface=args.interface, channel=args.channel)
        self._closers.insert(0, transport)
        self.client = RegisterClient(transport, timeout=args.timeout)

    def __enter__(self) -> _Session:
        return self

    def __exit__(self, *exc: object) -> None:
        for c in self._closers:
            (c.close if hasattr(c, "close") else c.shutdown)()


def _table(rows: list[dict[str, Any]], columns: list[str]) -> str:
    cells = [[str(r.get(c, "")) for c in columns] for r in rows]
    widths = [max(len(c), *(len(row[i]) for row in cells)) for i, c in enumerate(columns)]
    lines = ["  ".join(c.ljust(w) for c, w in zip(columns, widths, strict=True))]
    lines += ["  ".join(v.ljust(w) for v, w in zip(row, widths, strict=True)) for row in cells]
    return "\n".join(line.rstrip() for line in lines)


def _emit(args: argparse.Namespace, rows: list[dict[str, Any]], columns: list[str]) -> None:
    print(json.dumps(rows, indent=2) if args.json else _table(rows, columns))


def _scan(args: argparse.Namespace) -> int:
    from yori.hardware.bear.faults import BearFaultError

    with _Session(args) as s:
        s.client.retries = 0
        found = s.client.scan(s.ids)
    rows = [
        {
            "id": i,
            "firmware": ".".join(map(str, a.firmware)),
            "layout": a.layout_version,
            "error": f"{a.error:#04x}",
            "answers": len(ans),
        }
        for i, ans in found.items()
        for a in ans[:1]
    ]
    if not rows:
        raise BearFaultError(f"no BEAR answered on {args.interface}:{args.channel} ids {args.ids}")
    _emit(args, rows, ["id", "firmware", "layout", "error", "answers"])
    return 0


def _ping(args: argparse.Namespace) -> int:
    from yori.hardware.bear.faults import BearFaultError

    with _Session(args) as s:
        rows = []
        for i in s.ids:
            ans = s.client.ping(i)
            rows.append(
                {
                    "id": i,
                    "status": "ok"
                    if len(ans) == 1
                    else ("missing" if not ans else f"id conflict ({len(ans)})"),
                }
            )
    _emit(args, rows, ["id", "status"])
    bad = [r["id"] for r in rows if r["status"] != "ok"]
    if bad:
        raise BearFaultError(f"BEAR ids not answering cleanly: {bad}")
    return 0


def _read(args: argparse.Namespace) -> int:
    from yori.hardware.bear.registers import lookup

    regs = [lookup(n) for n in args.registers]
    with _Session(args) as s:
        rows = [
            {"id": i, "register": r.name, "value": s.client.read(i, r.name), "unit": r.unit}
            for i in s.ids
            for r in regs
        ]
    _emit(args, rows, ["id", "register", "value", "unit"])
    return 0


def _finite(text: str) -> float:
    """A finite number (argparse type): NaN and infinity never reach a node."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r}: the value must be a finite number")
    return value


def _bounded(lo: float, hi: float, what: str) -> Any:
    def parse(text: str) -> float:
        value = _finite(text)
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"{what} {text!r}: must be within [{lo:g}, {hi:g}] s")
        return value

    return parse


_period = _bounded(0.0, 3600.0, "period")
_timeout = _bounded(1e-4, 10.0, "timeout")


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"count {text!r}: must be 0 (until Ctrl-C) or more")
    return value


def _check_value(name: str, value: float) -> None:
    """Refuse a value the register's four bytes cannot hold (before opening the bus)."""
    from yori.hardware.bear.registers import lookup

    reg = lookup(name)
    if reg.dtype == "u32":
        ok = value == round(value) and 0 <= value <= 0xFFFFFFFF
        valid = "a whole number from 0 to 4294967295"
    else:
        ok = abs(value) <= F32_MAX
        valid = f"a number within +-{F32_MAX:.4g} (float32)"
    if not ok:
        raise InvalidInputError(f"bear write {reg.name} {value:g}: the register holds {valid}")


F32_MAX = 3.4028234663852886e38


def _write(args: argparse.Namespace) -> int:
    from yori.hardware.bear.faults import BearFaultError

    _check_value(args.register, args.value)
    with _Session(args) as s:
        acks = [(i, s.client.write(i, args.register, args.value)) for i in s.ids]
    rows = [
        {
            "id": i,
            "register": a.register.name,
            "requested": a.requested,
            "read_back": a.value,
            "applied": a.applied,
        }
        for i, a in acks
    ]
    _emit(args, rows, ["id", "register", "requested", "read_back", "applied"])
    refused = [i for i, a in acks if not a.applied]
    if refused:
        raise BearFaultError(
            f"{args.register} = {args.value} not applied on ids {refused} "
            "(BEAR ignores values beyond a limit or a mode change with torque on)"
        )
    return 0


def _save(args: argparse.Namespace) -> int:
    with _Session(args) as s:
        for i in s.ids:
            s.client.save(i)
    _emit(args, [{"id": i, "saved": True} for i in s.ids], ["id", "saved"])
    return 0


_MONITOR = (
    "torque_enable",
    "present_position",
    "present_velocity",
    "present_iq",
    "winding_temperature",
    "input_voltage",
)


def _monitor(args: argparse.Namespace) -> int:
    with _Session(args) as s:
        k = 0
        while args.count == 0 or k < args.count:
            rows = [
                {"sample": k, "id": i, **{n: round(s.client.read(i, n), 4) for n in _MONITOR}}
                for i in s.ids
            ]
            _emit(args, rows, ["sample", "id", *_MONITOR])
            k += 1
            if args.count == 0 or k < args.count:
                time.sleep(args.period)
    return 0
