"""``yori-cli kitchen``: the kitchen cell -- modules, frames, reach, MJCF generation.

Usage::

    yori-cli kitchen info [--layout FILE] [--json]
    yori-cli kitchen frames [FRAME...] [--layout FILE] [--json]
    yori-cli kitchen generate [--layout FILE] [--out DIR] [--robot ROBOT_XML]

``info`` lists the modules (type, bus ID, world pose), tools and objects; ``frames`` lists every
named frame (or the ones named) with its world position, description and the arms that can work
there, computed by the analytic IK over the waist range (:func:`arm_reach`; the JSON adds the
approach direction, MJCF site and the distance envelope's reach margin); ``generate`` writes ``cell.xml`` and ``scene.xml`` (default: the packaged model folder,
from the shipped layout).
"""

from __future__ import annotations

import argparse
import json
import math
import textwrap
from pathlib import Path
from typing import Any

__all__ = ["arm_reach", "register"]

WAIST_STEP = math.radians(10.0)
"""Waist step of the position-only scan, rad (the grid the executor's waist choice tries)."""
WRIST_PITCHES = 7
"""Wrist-pitch values (evenly over its range) of the position-only scan."""
SPAN_GAP_DEG = 15.0
"""Waist angles further apart than this (deg) are reported as separate spans."""


def register(sub: Any) -> None:
    p = sub.add_parser("kitchen", help="kitchen cell: modules, frames, MJCF scene generation")
    ksub = p.add_subparsers(dest="kitchen_command", metavar="KITCHEN_COMMAND")
    ksub.required = True
    for name, text, func in (
        ("info", "modules, tools and objects of a layout", _info),
        ("frames", "every named frame: pose, description, the arms that reach it", _frames),
    ):
        q = ksub.add_parser(name, help=text)
        q.add_argument("--layout", type=Path, help="layout file (default: shipped yori_cell)")
        q.add_argument("--json", action="store_true", help="machine-readable output")
        if name == "frames":
            q.add_argument(
                "names",
                nargs="*",
                metavar="FRAME",
                help="frames to show (a name ending in '.' shows a module's frames; default all)",
            )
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
    frames = _selected(layout, args.names)
    rows: list[dict[str, Any]] = []
    for f in frames:
        r = reach(layout, f)
        ik = {arm: arm_reach(layout, f, arm) for arm in ("left", "right")}
        rows.append(
            {
                "name": f.name,
                "kind": str(f.kind),
                "site": f.site,
                "position": [round(v, 4) for v in f.position],
                "approach": [round(float(v), 4) for v in f.approach],
                "movable": f.movable,
                "description": f.description,
                "arms": [arm for arm, r in ik.items() if r["exact_waist_deg"]],
                "arms_axis_relaxed": [
                    arm for arm, r in ik.items() if r["waist_deg"] and not r["exact_waist_deg"]
                ],
                "ik": ik,
                "arm": r.arm,
                "reach_margin": round(r.margin, 4),
            }
        )
    if args.json:
        print(json.dumps(rows, indent=2))
        return 0
    _print_frames(rows)
    return 0


def _selected(layout: Any, names: list[str]) -> list[Any]:
    """The frames named (a name ending in ``.`` selects a module's or body's frames), else all."""
    frames = layout.frames()
    if not names:
        return list(frames.values())
    out = []
    for name in names:
        if name.endswith("."):
            hits = [f for n, f in frames.items() if n.startswith(name)]
            if not hits:
                from yori.exceptions import UnknownNameError

                owners = sorted({n.split(".")[0] + "." for n in frames})
                raise UnknownNameError("frame owner", name, owners)
            out += hits
        else:
            out.append(layout.frame(name))
    return out


def _print_frames(rows: list[dict[str, Any]]) -> None:
    print(
        f"{'frame':30s} {'kind':7s} {'x':>6s} {'y':>6s} {'z':>5s}  {'arms':14s} "
        f"{'left: waist deg':22s} {'right: waist deg':22s}"
    )
    for row in rows:
        x, y, z = row["position"]
        arms = "+".join(row["arms"]) or "-"
        if row["arms_axis_relaxed"]:
            arms += f" ({'+'.join(row['arms_axis_relaxed'])})"
        left, right = (_waist_text(row["ik"][arm]) for arm in ("left", "right"))
        print(
            f"{row['name']:30s} {row['kind']:7s} {x:6.3f} {y:6.3f} {z:5.3f}  {arms:14s} "
            f"{left:22s} {right:22s}".rstrip()
        )
        if row["description"]:
            print(
                textwrap.fill(
                    row["description"], 100, initial_indent=" " * 4, subsequent_indent=" " * 4
                )
            )
    print(
        "\narms: the arms whose tool point gets onto the frame with the tool axis along its "
        "approach (in\nparentheses: only with the axis relaxed); analytic IK, every joint within"
        " its limits.\nwaist: the waist angles (deg) from which the tool point gets there, axis"
        " free [with the axis\nalong the approach]; -: out of reach."
    )


def _waist_text(r: dict[str, Any]) -> str:
    if not r["waist_deg"]:
        return "-"
    text = " ".join(f"{lo:+.0f}..{hi:+.0f}" for lo, hi in r["waist_deg"])
    if r["exact_waist_deg"]:
        text += " [" + ",".join(f"{w:+.0f}" for w in r["exact_waist_deg"]) + "]"
    return text


def arm_reach(layout: Any, frame: Any, arm: str) -> dict[str, Any]:
    """Where ``arm`` can work at ``frame``, by the analytic IK with every joint of the 6-joint
    chain (waist included) within its limits.

    ``waist_deg``: the waist angles (deg, as ``[lo, hi]`` spans) from which the tool point gets
    onto the frame with the tool axis free -- what the engine asks when it turns the waist
    before a block, and what its last IK attempt inside a block settles for. The waist in
    :data:`WAIST_STEP` steps, the wrist pitch over :data:`WRIST_PITCHES` values held, shoulder
    and elbow solved in closed form. ``exact_waist_deg``: the waist angles (one per IK branch)
    at which the tool axis also lies along the frame's approach (the full pose; the wrist roll
    is free, so the roll about the axis does not matter).
    """
    import numpy as np

    from yori.kitchen.reach import shoulder_centre
    from yori.planning.ik.analytic import chain_limits, solve_analytic
    from yori.planning.ik.analytic_position import solve_analytic_position
    from yori.planning.ik.limits import TCP_OFFSET
    from yori.robot.dh import A3, A4, D3, D5

    base = _rot_z(layout.robot.yaw)
    base[:3, 3] = layout.robot.position
    T = np.linalg.solve(base, frame.matrix())  # the frame in the body (torso) frame
    lo, hi = chain_limits(arm, None, None)
    ee = T.copy()
    ee[:3, 3] -= TCP_OFFSET * T[:3, 2]  # wrist centre: the tool point is 0.15 m along z
    exact = solve_analytic(arm, ee, "model", lower=lo, upper=hi).feasible
    longest = math.hypot(A3 + A4 + TCP_OFFSET, D3 + D5)  # shoulder centre to tool point
    waists: list[float] = []
    for waist in np.arange(math.ceil(lo[0] / WAIST_STEP), hi[0] / WAIST_STEP + 1e-9) * WAIST_STEP:
        if np.linalg.norm(T[:3, 3] - shoulder_centre(arm, float(waist))) > longest:
            continue  # no joint values put the tool point that far from the shoulder
        for pitch in sorted(np.linspace(lo[4], hi[4], WRIST_PITCHES), key=abs):
            hold = np.array([waist, 0.0, 0.0, 0.0, pitch, 0.0])
            if solve_analytic_position(
                arm, T[:3, 3], hold, TCP_OFFSET, lower=lo, upper=hi
            ).feasible:
                waists.append(float(waist))
                break
    return {
        "waist_deg": _spans(waists),
        "exact_waist_deg": sorted({round(math.degrees(float(b.q[0])), 1) for b in exact}),
    }


def _rot_z(angle: float) -> Any:
    import numpy as np

    T = np.eye(4)
    c, s = math.cos(angle), math.sin(angle)
    T[:2, :2] = [[c, -s], [s, c]]
    return T


def _spans(waists: list[float]) -> list[list[float]]:
    """Sorted waist angles (rad) -> ``[[lo, hi], ...]`` in degrees, split at gaps."""
    spans: list[list[float]] = []
    for w in sorted(math.degrees(v) for v in waists):
        if spans and w - spans[-1][1] <= SPAN_GAP_DEG:
            spans[-1][1] = round(w, 1) + 0.0  # + 0.0: no "-0"
        else:
            spans.append([round(w, 1) + 0.0, round(w, 1) + 0.0])
    return spans


def _generate(args: argparse.Namespace) -> int:
    from yori.kitchen.paths import generate

    for path in generate(_layout(args), args.out, args.robot):
        print(path)
    return 0
