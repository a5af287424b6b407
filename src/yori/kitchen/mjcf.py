"""MJCF scene generator: the kitchen cell (``cell.xml``) and the robot in it (``scene.xml``).

Pure standard library (``xml.etree``): generating needs no MuJoCo. Names in the MJCF:

* module ``m``: a static body ``m`` (geoms ``m/<part>``), one site per frame named
  :func:`~yori.kitchen.frames.site_name` of the frame (``deep_fryer__basket_mount``);
* tool / object ``b``: a free body ``b`` with joint ``b__joint`` and a site ``b__grasp``
  (tools with a tip: ``b__tip``); mass and inertia come from its geoms (mass split by volume);
* the robot keeps its own names (``left_tcp`` / ``right_tcp`` sites, joints as in the robot file).

Collision bits: robot geoms are contype 2 / conaffinity 1 (the robot file), static cell geoms
1 / 2 (touch the robot and movables), movable geoms 3 / 3 (touch everything) with priority 1
so their material friction is the one used. Latching (a weld equality per arm and movable) and
the contact exclusion between a held body and the arm's flange are added by the simulation
backend (:mod:`yori.hardware.sim.scene`), not written here.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from yori.kitchen.errors import KitchenLayoutError
from yori.kitchen.frames import quat_from_matrix, site_name
from yori.kitchen.geometry import Prim, body_prims, module_prims
from yori.kitchen.layout import KitchenLayout, ObjectSpec, ToolSpec

__all__ = [
    "SETTLE_CLEARANCE",
    "RobotMJCF",
    "cell_xml",
    "inspect_robot",
    "joint_name",
    "scene_xml",
    "write_scene",
]

SETTLE_CLEARANCE = 0.002  # movables start this far above their resting frame, m
_RGBA = {
    "cabinet": "0.86 0.87 0.88 1",
    "steel": "0.62 0.64 0.66 1",
    "panel": "0.25 0.26 0.28 1",
    "glass": "0.08 0.08 0.10 0.9",
    "oil": "0.85 0.62 0.15 0.6",
    "water": "0.35 0.55 0.9 0.5",
}
_BODY_RGBA = {
    "food": "0.78 0.52 0.25 1",
    "plate": "0.96 0.96 0.94 1",
    "tray": "0.7 0.72 0.75 1",
    "box": "0.72 0.56 0.38 1",
}


def joint_name(body: str) -> str:
    """Free-joint name of a movable body."""
    return f"{body}__joint"


@dataclass(frozen=True, slots=True)
class RobotMJCF:
    """What the scene needs to know about the robot file."""

    root: str
    pos: tuple[float, float, float]
    quat: tuple[float, float, float, float]
    flanges: tuple[str, ...]  # bodies that carry the left_tcp / right_tcp sites


def inspect_robot(path: Path) -> RobotMJCF:
    """Parse the robot MJCF: its root body pose and the bodies holding the tcp sites."""
    try:
        tree = ET.parse(path)
    except (OSError, ET.ParseError) as exc:
        raise KitchenLayoutError(str(path), f"cannot read the robot MJCF: {exc}") from None
    world = tree.getroot().find("worldbody")
    root = None if world is None else world.find("body")
    if root is None:
        raise KitchenLayoutError(str(path), "the robot MJCF has no root body in <worldbody>")
    pos = tuple(float(v) for v in root.get("pos", "0 0 0").split())
    quat = tuple(float(v) for v in root.get("quat", "1 0 0 0").split())
    flanges = []
    for body in root.iter("body"):
        sites = {s.get("name") for s in body.findall("site")}
        if sites & {"left_tcp", "right_tcp"}:
            flanges.append(body.get("name", ""))
    return RobotMJCF(
        root.get("name", ""),
        (pos[0], pos[1], pos[2]),
        (quat[0], quat[1], quat[2], quat[3]),
        tuple(flanges),
    )


def _f(*values: float, digits: int = 6) -> str:
    out = []
    for v in values:
        s = f"{v:.{digits}f}".rstrip("0").rstrip(".")
        out.append("0" if s in ("-0", "") else s)
    return " ".join(out)


def _quat(R: np.ndarray) -> str:
    return _f(*quat_from_matrix(R), digits=10)


def _geom(parent: ET.Element, owner: str, p: Prim, cls: str, mass: float | None = None) -> None:
    attrs = {
        "name": f"{owner}/{p.name}",
        "class": cls if p.collide else "kitchen_visual",
        "type": p.type,
        "pos": _f(*p.pos),
        "size": _f(*p.size),
        "material": p.material,
    }
    if p.fromto is not None:
        del attrs["pos"]
        attrs["fromto"] = _f(*p.fromto)
    if mass is not None and p.collide:
        attrs["mass"] = f"{mass:.9g}"
    ET.SubElement(parent, "geom", attrs)


def _defaults(root: ET.Element) -> None:
    top = ET.SubElement(root, "default")
    k = ET.SubElement(top, "default", {"class": "kitchen"})
    ET.SubElement(
        k,
        "geom",
        {"contype": "1", "conaffinity": "2", "group": "1", "friction": "0.6 0.005 0.0001"},
    )
    ET.SubElement(k, "site", {"group": "5", "size": "0.012", "rgba": "0.1 0.8 0.3 0.6"})
    vis = ET.SubElement(k, "default", {"class": "kitchen_visual"})
    ET.SubElement(vis, "geom", {"contype": "0", "conaffinity": "0", "group": "1", "mass": "0"})
    mov = ET.SubElement(k, "default", {"class": "kitchen_movable"})
    ET.SubElement(
        mov,
        "geom",
        {
            "contype": "3",
            "conaffinity": "3",
            "group": "3",
            "priority": "1",
            "condim": "4",
            "solref": "0.004 1",
        },
    )
    ET.SubElement(mov, "site", {"group": "5", "size": "0.008", "rgba": "1 0.2 0.2 0.8"})


def _assets(root: ET.Element, layout: KitchenLayout) -> None:
    asset = ET.SubElement(root, "asset")
    ET.SubElement(
        asset,
        "texture",
        {
            "name": "floor_tex",
            "type": "2d",
            "builtin": "checker",
            "rgb1": "0.32 0.33 0.36",
            "rgb2": "0.4 0.41 0.44",
            "width": "300",
            "height": "300",
        },
    )
    ET.SubElement(
        asset,
        "material",
        {"name": "floor", "texture": "floor_tex", "texrepeat": "8 8", "reflectance": "0.05"},
    )
    for name, rgba in _RGBA.items():
        ET.SubElement(asset, "material", {"name": name, "rgba": rgba})
    bodies: list[ToolSpec | ObjectSpec] = [*layout.tool_specs, *layout.object_specs]
    for body in bodies:
        rgb = body.material.rgb
        rgba = _BODY_RGBA.get(body.type, "0.7 0.72 0.75 1") if rgb is None else _f(*rgb, 1.0)
        ET.SubElement(asset, "material", {"name": f"{body.name}_mat", "rgba": rgba})


def _movable(world: ET.Element, layout: KitchenLayout, body: ToolSpec | ObjectSpec) -> None:
    T = layout.body_pose(body.name)
    pos = T[:3, 3] + np.array([0.0, 0.0, SETTLE_CLEARANCE])
    el = ET.SubElement(
        world,
        "body",
        {
            "name": body.name,
            "pos": _f(*pos),
            "quat": _quat(T[:3, :3]),
            "childclass": "kitchen_movable",
        },
    )
    ET.SubElement(el, "freejoint", {"name": joint_name(body.name)})
    prims = body_prims(body, T[:3, :3].T @ layout.frame(f"{body.name}.grasp").approach)
    total = sum(p.volume for p in prims if p.collide)
    for p in prims:
        _geom(el, body.name, p, "kitchen_movable", body.mass * p.volume / total)
        el[-1].set("friction", _f(body.material.friction, 0.005, 0.0001))
    g = body.grasp_spec()
    frame = layout.frame(f"{body.name}.grasp")
    ET.SubElement(
        el,
        "site",
        {"name": frame.site, "pos": _f(*g.position), "quat": _quat(T[:3, :3].T @ frame.rotation)},
    )
    if isinstance(body, ToolSpec) and body.tip is not None:
        ET.SubElement(el, "site", {"name": site_name(f"{body.name}.tip"), "pos": _f(*body.tip)})


def cell_xml(layout: KitchenLayout) -> str:
    """The cell without the robot: floor, modules with frame sites, tools and objects."""
    root = ET.Element("mujoco", {"model": f"{layout.name}_cell"})
    root.append(
        ET.Comment(" generated by `yori-cli kitchen generate` from the layout; do not edit ")
    )
    ET.SubElement(root, "compiler", {"angle": "radian", "autolimits": "true"})
    _defaults(root)
    _assets(root, layout)
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(
        world, "light", {"name": "top", "pos": "0 0 3.2", "dir": "0 0 -1", "diffuse": "0.8 0.8 0.8"}
    )
    ET.SubElement(
        world,
        "geom",
        {
            "name": "floor",
            "class": "kitchen",
            "type": "plane",
            "size": "0 0 0.05",
            "material": "floor",
        },
    )
    frames = layout.frames()
    for m in layout.module_specs:
        M = layout.module_pose(m.name)
        el = ET.SubElement(
            world,
            "body",
            {
                "name": m.name,
                "pos": _f(*M[:3, 3]),
                "quat": _quat(M[:3, :3]),
                "childclass": "kitchen",
            },
        )
        for p in module_prims(m):
            _geom(el, m.name, p, "kitchen")
        for spec in m.frames:
            f = frames[f"{m.name}.{spec.name}"]
            R = M[:3, :3].T @ f.rotation
            ET.SubElement(el, "site", {"name": f.site, "pos": _f(*spec.position), "quat": _quat(R)})
    bodies: list[ToolSpec | ObjectSpec] = [*layout.tool_specs, *layout.object_specs]
    for body in bodies:
        _movable(world, layout, body)
    return _text(root)


def scene_xml(layout: KitchenLayout, robot_file: str, robot: RobotMJCF) -> str:
    """The robot (``robot_file``, relative to the scene) placed in the cell (``cell.xml``)."""
    root = ET.Element("mujoco", {"model": layout.name})
    root.append(
        ET.Comment(" generated by `yori-cli kitchen generate` from the layout; do not edit ")
    )
    ET.SubElement(root, "option", {"timestep": "0.001", "integrator": "implicitfast"})
    target = np.array(layout.robot.position)
    placed = np.allclose(robot.pos, target, atol=1e-9) and abs(layout.robot.yaw) < 1e-12
    placed = placed and np.allclose(robot.quat, (1.0, 0.0, 0.0, 0.0), atol=1e-12)
    if placed:
        ET.SubElement(root, "include", {"file": robot_file})
    else:  # the robot file is not at the layout's pose: attach it inside a frame
        asset = ET.SubElement(root, "asset")
        ET.SubElement(asset, "model", {"name": "robot", "file": robot_file})
        world = ET.SubElement(root, "worldbody")
        half = layout.robot.yaw / 2.0
        frame = ET.SubElement(
            world,
            "frame",
            {
                "pos": _f(*(target - np.array(robot.pos))),
                "quat": _f(math.cos(half), 0, 0, math.sin(half)),
            },
        )
        ET.SubElement(frame, "attach", {"model": "robot", "body": robot.root, "prefix": ""})
    ET.SubElement(root, "include", {"file": "cell.xml"})
    visual = ET.SubElement(root, "visual")
    ET.SubElement(visual, "headlight", {"diffuse": "0.6 0.6 0.6", "ambient": "0.3 0.3 0.3"})
    ET.SubElement(
        visual,
        "global",
        {"azimuth": "150", "elevation": "-35", "offwidth": "1280", "offheight": "720"},
    )
    ET.SubElement(root, "statistic", {"center": "0 0 0.9", "extent": "2.2"})
    return _text(root)


def _text(root: ET.Element) -> str:
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def write_scene(layout: KitchenLayout, out_dir: Path, robot_xml: Path) -> tuple[Path, Path]:
    """Write ``cell.xml`` and ``scene.xml`` into ``out_dir``; returns their paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    rel = Path(os.path.relpath(robot_xml.resolve(), out_dir.resolve())).as_posix()
    cell = out_dir / "cell.xml"
    scene = out_dir / "scene.xml"
    cell.write_text(cell_xml(layout))
    scene.write_text(scene_xml(layout, rel, inspect_robot(robot_xml)))
    return cell, scene
