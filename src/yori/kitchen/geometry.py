"""Collision geometry of modules, tools and objects as primitive lists (no MuJoCo needed).

Everything is built from boxes and cylinders in the owner's frame (module frame: floor, front
edge, x away from the robot; body frame: bottom centre). Dimensions come from the layout's
``size`` and frames plus the constants below (assumptions, listed in the model README).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from yori.kitchen.specs import FrameKind, ModuleSpec, ObjectSpec, ToolSpec

__all__ = [
    "INTERFACE_LENGTH",
    "WALL",
    "Prim",
    "body_prims",
    "module_prims",
]

WALL = 0.015  # sheet/wall thickness of vats, ovens, cabinets' open parts, m
THIN = 0.005  # basket / pot wall thickness, m
INTERFACE_LENGTH = 0.06  # tool-changer post from the grasp point toward the flange, m
POST = 0.018  # half side of the tool-changer post, m

STEP_KINDS = (FrameKind.SLOT, FrameKind.MOUNT, FrameKind.TOOL)
"""Frame kinds whose height sets a stepped module's rear step (not ``work`` waypoints)."""


class Prim(NamedTuple):
    """One primitive: ``size`` is MuJoCo's (half extents for boxes, radius + half height)."""

    name: str
    type: str  # "box" | "cylinder"
    pos: tuple[float, float, float]
    size: tuple[float, ...]
    material: str
    collide: bool = True
    fromto: tuple[float, ...] | None = None  # capsules: end points instead of pos

    @property
    def volume(self) -> float:
        if self.fromto is not None:
            a, b = np.asarray(self.fromto[:3]), np.asarray(self.fromto[3:])
            r = self.size[0]
            return math.pi * r * r * float(np.linalg.norm(b - a)) + 4.0 / 3.0 * math.pi * r**3
        if self.type == "box":
            return 8.0 * self.size[0] * self.size[1] * self.size[2]
        return 3.141592653589793 * self.size[0] ** 2 * 2.0 * self.size[1]


def _box(
    name: str,
    lo: tuple[float, float, float],
    hi: tuple[float, float, float],
    mat: str,
    collide: bool = True,
) -> Prim:
    c = tuple((a + b) / 2.0 for a, b in zip(lo, hi, strict=True))
    h = tuple(abs(b - a) / 2.0 for a, b in zip(lo, hi, strict=True))
    return Prim(name, "box", (c[0], c[1], c[2]), h, mat, collide)


def _open_box(
    prefix: str,
    cx: float,
    cy: float,
    z0: float,
    inner: tuple[float, float],
    height: float,
    t: float,
    mat: str,
) -> list[Prim]:
    """A vessel open at the top: floor + four walls; ``inner`` = inner half extents (x, y)."""
    ix, iy = inner
    return [
        _box(
            f"{prefix}floor",
            (cx - ix - t, cy - iy - t, z0),
            (cx + ix + t, cy + iy + t, z0 + t),
            mat,
        ),
        _box(
            f"{prefix}wall_front",
            (cx - ix - t, cy - iy - t, z0),
            (cx - ix, cy + iy + t, z0 + height),
            mat,
        ),
        _box(
            f"{prefix}wall_back",
            (cx + ix, cy - iy - t, z0),
            (cx + ix + t, cy + iy + t, z0 + height),
            mat,
        ),
        _box(
            f"{prefix}wall_left", (cx - ix, cy + iy, z0), (cx + ix, cy + iy + t, z0 + height), mat
        ),
        _box(
            f"{prefix}wall_right", (cx - ix, cy - iy - t, z0), (cx + ix, cy - iy, z0 + height), mat
        ),
    ]


def _open_front(prefix: str, d: float, w: float, z0: float, z1: float, mat: str) -> list[Prim]:
    """A cavity open toward the robot (oven, broiler): floor, top, sides, back."""
    t = WALL
    return [
        _box(f"{prefix}floor", (0.0, -w / 2, z0), (d, w / 2, z0 + t + 0.005), mat),
        _box(f"{prefix}top", (0.0, -w / 2, z1 - t), (d, w / 2, z1), mat),
        _box(f"{prefix}side_left", (0.0, w / 2 - t, z0), (d, w / 2, z1), mat),
        _box(f"{prefix}side_right", (0.0, -w / 2, z0), (d, -w / 2 + t, z1), mat),
        _box(f"{prefix}back", (d - t, -w / 2, z0), (d, w / 2, z1), mat),
    ]


def module_prims(m: ModuleSpec) -> list[Prim]:
    """Primitives of module ``m`` in its module frame (a stepped module's rear step is as
    high as the frames things rest on there; waypoints in the air do not shape it): one
    short entry per module type."""
    d, w, h = m.size
    cabinet = _box("cabinet", (0.0, -w / 2, 0.0), (d, w / 2, h), "cabinet")
    kind = m.type
    if kind in ("storage_shelf", "tool_rack", "dish_trolley"):
        return _stepped(m)
    if kind in ("deep_fryer", "pasta_cooker"):
        return [cabinet, *_vat(m, "oil" if kind == "deep_fryer" else "water")]
    if kind == "induction_cooktop":
        return [
            cabinet,
            Prim("zone", "cylinder", (0.20, 0.0, h + 0.0005), (0.12, 0.0005), "glass", False),
        ]
    if kind == "rotating_pot":
        plate = Prim("plate", "cylinder", (0.22, 0.0, h + 0.03), (0.13, 0.03), "steel")
        column = _box("column", (d - 0.06, -0.08, h), (d, 0.08, h + 0.55), "panel")
        return [cabinet, plate, column]
    if kind == "spice_dispenser":
        column = _box("column", (d - 0.08, -0.08, h), (d, 0.08, h + 0.62), "panel")
        head = _box("head", (0.12, -0.08, h + 0.48), (d - 0.08, 0.08, h + 0.60), "panel")
        nozzles = [
            Prim(f"nozzle_{i}", "cylinder", (0.20, y, h + 0.47), (0.012, 0.01), "steel")
            for i, y in enumerate((-0.04, 0.0, 0.04))
        ]
        tray = _box("drip_tray", (0.10, -0.10, h), (0.30, 0.10, h + 0.003), "steel", collide=False)
        return [cabinet, column, head, *nozzles, tray]
    if kind == "convection_oven":
        return [cabinet, *_open_front("cavity_", d, w, h, h + 0.32, "steel")]
    if kind == "salamander_broiler":
        top = m.size[2]
        return [
            _box("grill", (0.0, -w / 2, 0.0), (d, w / 2, 0.02), "steel"),
            _box("heater", (0.0, -w / 2, top - 0.10), (d, w / 2, top), "panel"),
            _box("back", (d - WALL, -w / 2, 0.02), (d, w / 2, top - 0.10), "steel"),
        ]
    if kind == "food_processor":
        base = _box("motor", (0.26, -0.12, h), (d, 0.12, h + 0.22), "panel")
        return [
            cabinet,
            base,
            *_open_box("chamber_", 0.15, 0.0, h, (0.07, 0.07), 0.14, WALL, "glass"),
        ]
    return [cabinet]


def _stepped(m: ModuleSpec) -> list[Prim]:
    """A stepped module (shelf, rack, trolley): a front cabinet and a rear step as high as the
    frames things rest on there."""
    d, w, h = m.size
    split = m.step_depth or d / 2.0
    back = [f.position[2] for f in m.frames if f.kind in STEP_KINDS and f.position[0] > split]
    upper = m.step_height or (max(back) if back else h + 0.2)
    front = _box("cabinet", (0.0, -w / 2, 0.0), (split, w / 2, h), "cabinet")
    rear = _box("upper", (split, -w / 2, 0.0), (d, w / 2, upper), "cabinet")
    return [front, rear]


def _vat(m: ModuleSpec, bath: str) -> list[Prim]:
    """A vat on the cabinet (fryer, pasta cooker), its ``bath`` (a visual only) and controls."""
    d, w, h = m.size
    cx = d / 2.0
    out = _open_box("vat_", cx, 0.0, h, (0.11, 0.12), 0.16, WALL, "steel")
    out.append(
        _box(
            f"{bath}",
            (cx - 0.11, -0.12, h + WALL),
            (cx + 0.11, 0.12, h + 0.04),
            bath,
            collide=False,
        )
    )
    out.append(_box("controls", (d - 0.07, -w / 2, h), (d, w / 2, h + 0.25), "panel"))
    return out


def _interface(grasp: tuple[float, float, float], approach: np.ndarray, mat: str) -> Prim:
    """The tool-changer post: a capsule from the grasp point back toward the flange."""
    u = approach / np.linalg.norm(approach)
    end = np.asarray(grasp) - INTERFACE_LENGTH * u
    fromto = (*grasp, *(float(v) for v in end))
    return Prim("interface", "capsule", (0.0, 0.0, 0.0), (POST,), mat, True, fromto)


def is_disc(body: ToolSpec | ObjectSpec) -> bool:
    """Whether the body is a cylinder (its x size the diameter): a cylinder-shaped object, the
    induction pan."""
    if isinstance(body, ObjectSpec):
        return body.shape == "cylinder"
    return body.type == "induction_pan"


def body_prims(body: ToolSpec | ObjectSpec, approach: np.ndarray) -> list[Prim]:
    """Primitives of a tool or object in its body frame (origin at the bottom centre);
    ``approach`` is the grasp approach direction in the body frame (orients the post)."""
    sx, sy, sz = body.size
    g = body.grasp_spec()
    gx, gy, gz = g.position
    mat = f"{body.name}_mat"
    disc = Prim("body", "cylinder", (0.0, 0.0, sz / 2), (sx / 2, sz / 2), mat)
    if isinstance(body, ObjectSpec):
        if is_disc(body):
            return [disc]
        return [_box("body", (-sx / 2, -sy / 2, 0.0), (sx / 2, sy / 2, sz), mat)]
    out: list[Prim]
    if body.type in ("fry_basket", "pot"):
        out = _open_box("", 0.0, 0.0, 0.0, (sx / 2 - THIN, sy / 2 - THIN), sz, THIN, mat)
    elif is_disc(body):
        out = [disc]
    else:  # tongs, spatula, squeegee: a bar / blade
        out = [_box("body", (-sx / 2, -sy / 2, 0.0), (sx / 2, sy / 2, sz), mat)]
    if gx < -sx / 2:  # handle from the front edge out to the grasp point (riser if above)
        edge = -sx / 2
        if gz > sz:
            out.append(
                _box(
                    "riser",
                    (edge - 0.012, gy - 0.008, sz - 0.01),
                    (edge, gy + 0.008, gz + 0.008),
                    mat,
                )
            )
        out.append(
            _box("handle", (gx, gy - 0.012, gz - 0.008), (edge, gy + 0.012, gz + 0.008), mat)
        )
    out.append(_interface(g.position, approach, mat))
    return out
