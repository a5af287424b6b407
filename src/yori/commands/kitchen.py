"""``yori-cli kitchen``: the kitchen cell -- modules, frames, reach, MJCF generation.

Usage::

    yori-cli kitchen info [--layout FILE] [--json]
    yori-cli kitchen frames [--layout FILE] [--json]
    yori-cli kitchen generate [--layout FILE] [--out DIR] [--robot ROBOT_XML]

``info`` lists the modules (type, bus ID, world pose), tools and objects; ``frames`` lists every
named frame with its world position, approach direction, MJCF site and the best arm's reach
margin; ``generate`` writes ``cell.xml`` and ``scene.xml`` (default: the packaged model folder,
from the shipped layout).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser("kitchen", help="kitchen cell: modules, frames, MJCF scene generation")
    ksub = p.add_subparsers(dest="kitchen_command", metavar="KITCHEN_COMMAND")
    ksub.required = True
    for name, text, func in (
        ("info", "modules, tools and objects of a layout", _info),
        ("frames", "every named frame with pose, site and reach margin", _frames),
    ):
        q = ksub.add_parser(name, help=text)
        q.add_argument("--layout", type=Path, help="layout file (default: shipped yori_cell)")
        q.add_argument("--json", action="store_true", help="machine-readable output")
        q.set_defaults(func=func)
    g = ksub.add_parser("generate", help="write cell.xml and scene.xml from a layout")
    g.add_argument("--layout", type=Path, help="layout file (default: shipped yori_cell)")
    g.add_argument("--out", type=Path, help="output folder (default: packaged yori_kitchen)")
    g.add_argument("--robot", type=Path, help="robot MJCF to include (default: packaged)")
    g.set_defaults(func=_generate)


def _layout(args: argparse.Namespace) -> Any:
    from yori.kitchen import load_default_layout, load_layout

    return load_layout(args.layout) if args.layout else load_default_layout()


def _info(args: argparse.Namespace) -> int:
    layout = _layout(args)
    modules = []
    for m in layout.module_specs:
        T = layout.module_pose(m.name)
        yaw = math.atan2(T[1, 0], T[0, 0])
        modules.append(
            {
                "name": m.name,
                "type": m.type,
                "bus_id": m.bus_id,
                "position": [round(float(v), 4) for v in T[:3, 3]],
                "yaw_deg": round(math.degrees(yaw), 2),
                "frames": [f.name for f in m.frames],
            }
        )
    bodies = [
        {
            "name": b.name,
            "type": b.type,
            "mass": b.mass,
            "at": b.at,
            "friction": b.material.friction,
        }
        for b in (*layout.tool_specs, *layout.object_specs)
    ]
    if args.json:
        print(json.dumps({"name": layout.name, "modules": modules, "bodies": bodies}, indent=2))
        return 0
    print(
        f"kitchen {layout.name}: {len(modules)} modules, {len(layout.tool_specs)} tools, "
        f"{len(layout.object_specs)} objects"
    )
    print(f"{'module':16s} {'type':20s} {'bus':>3s} {'x':>7s} {'y':>7s} {'yaw':>7s}  frames")
    for m in modules:
        x, y, _ = m["position"]
        print(
            f"{m['name']:16s} {m['type']:20s} {m['bus_id']:3d} {x:7.3f} {y:7.3f} "
            f"{m['yaw_deg']:7.1f}  {', '.join(m['frames'])}"
        )
    print(f"\n{'body':16s} {'type':14s} {'mass kg':>7s} {'mu':>5s}  at")
    for b in bodies:
        print(f"{b['name']:16s} {b['type']:14s} {b['mass']:7.3f} {b['friction']:5.2f}  {b['at']}")
    return 0


def _frames(args: argparse.Namespace) -> int:
    from yori.kitchen.reach import reach

    layout = _layout(args)
    rows: list[dict[str, Any]] = []
    for f in layout.frames().values():
        r = reach(layout, f)
        rows.append(
            {
                "name": f.name,
                "kind": str(f.kind),
                "site": f.site,
                "position": [round(v, 4) for v in f.position],
                "approach": [round(float(v), 4) for v in f.approach],
                "movable": f.movable,
                "arm": r.arm,
                "reach_margin": round(r.margin, 4),
            }
        )
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    print(
        f"{'frame':28s} {'kind':7s} {'x':>7s} {'y':>7s} {'z':>6s}  {'approach':18s} "
        f"{'arm':5s} {'margin':>6s}"
    )
    for row in rows:
        x, y, z = row["position"]
        a = ",".join(f"{v:+.2f}" for v in row["approach"])
        print(
            f"{row['name']:28s} {row['kind']:7s} {x:7.3f} {y:7.3f} {z:6.3f}  {a:18s} "
            f"{row['arm']:5s} {row['reach_margin']:6.3f}"
        )
    return 0


def _generate(args: argparse.Namespace) -> int:
    from yori.kitchen.paths import generate

    for path in generate(_layout(args), args.out, args.robot):
        print(path)
    return 0
