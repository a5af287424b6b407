"""The robot as a kinematic tree of links, built from the description and the DH table.

Both model writers (:mod:`yori.robot.urdf_writer`, :mod:`yori.robot.mjcf_writer`) consume this
tree, so URDF and MJCF cannot disagree. Link ``i`` of an arm is DH frame ``i``; every joint turns
about its link's local z axis (left arm) or -z (right arm, the mirror image). Joint zero is the
model convention (see :mod:`yori.robot.dh`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from yori.robot import dh
from yori.robot.description import ARM_JOINTS, RobotDescription
from yori.robot.inertia import MassProperties, combine, part_mass_properties

__all__ = ["Geom", "LinkNode", "build_tree", "mirror_transform"]

FloatArray = NDArray[np.float64]
_S3 = np.diag([1.0, -1.0, 1.0])


@dataclass(frozen=True)
class Geom:
    """A collision + visual primitive in its link frame (capsule/cylinder by fromto, or box)."""

    name: str
    type: str
    size: tuple[float, ...]
    fromto: tuple[float, ...] | None = None
    pos: tuple[float, float, float] | None = None
    rgba: str = "0.25 0.25 0.28 1"


@dataclass(frozen=True)
class LinkNode:
    """One link: its parent, the joint that moves it (None = fixed) and its contents."""

    name: str
    parent: str | None
    origin: FloatArray
    joint: str | None = None
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
    lower: float = 0.0
    upper: float = 0.0
    effort: float = 0.0
    velocity: float = 0.0
    inertial: MassProperties | None = None
    geoms: tuple[Geom, ...] = ()
    sites: tuple[tuple[str, tuple[float, float, float]], ...] = field(default_factory=tuple)


def mirror_transform(T: FloatArray) -> FloatArray:
    """Mirror a parent_T_child transform in the xz-plane."""
    return dh.MIRROR @ T @ dh.MIRROR


def _mirror_geom(g: Geom, prefix: str) -> Geom:
    def flip(v: tuple[float, ...]) -> tuple[float, ...]:
        out = list(v)
        for i in range(1, len(out), 3):
            out[i] = -out[i]
        return tuple(out)

    return Geom(
        name=prefix + g.name,
        type=g.type,
        size=g.size,
        fromto=flip(g.fromto) if g.fromto else None,
        pos=flip(g.pos) if g.pos else None,  # type: ignore[arg-type]
        rgba=g.rgba,
    )


def _arm_geoms(desc: RobotDescription) -> dict[str, tuple[Geom, ...]]:
    a3, a4, d5 = dh.A3, dh.A4, dh.D5
    grey, dark = "0.2 0.2 0.22 1", "0.55 0.55 0.6 1"
    return {
        "shoulder_yaw": (
            Geom("pitch_act", "cylinder", (0.056,), (0, 0.035, 0, 0, 0.085, 0), rgba=dark),
        ),
        "shoulder_pitch": (
            Geom("upper_arm", "capsule", (0.025,), (0.07, 0, 0, a3, 0, 0), rgba=grey),
            Geom("elbow_act", "cylinder", (0.056,), (0.06, 0, -0.055, 0.06, 0, -0.005), rgba=dark),
        ),
        "elbow": (
            Geom("forearm", "capsule", (0.02,), (0.0, 0, 0, a4, 0, 0), rgba=grey),
            Geom(
                "wrist_pitch_act",
                "cylinder",
                (0.032,),
                (a4, 0, d5 + 0.016, a4, 0, d5 + 0.05),
                rgba=dark,
            ),
        ),
        "wrist_pitch": (
            Geom("wrist_roll_act", "cylinder", (0.032,), (0, -0.018, 0, 0, 0.018, 0), rgba=dark),
        ),
        "wrist_roll": (
            Geom("tool_changer", "box", (0.035, 0.035, 0.025), pos=(0, 0, 0.06), rgba=dark),
        ),
    }


def _link_mass(desc: RobotDescription, link: str) -> MassProperties:
    return combine(part_mass_properties(p, desc.actuators) for p in desc.links[link])


def build_tree(desc: RobotDescription) -> list[LinkNode]:
    """All links in parent-before-child order: base, waist_link, then each arm (link by link,
    as the DH table gives them)."""
    row2 = dh.DH_ROWS[1]
    left_yaw_origin = dh.link_transform(0, 0, 0, dh.THETA_OFFSET) @ dh.link_transform(
        row2[0], row2[1], row2[2], row2[3]
    )
    nodes = [_base(desc), _waist(desc, left_yaw_origin)]
    geoms = _arm_geoms(desc)
    for side in ("left", "right"):
        nodes += _arm(desc, side, left_yaw_origin, geoms)
    return nodes


def _base(desc: RobotDescription) -> LinkNode:
    """The fixed base: pedestal and torso."""
    base_geoms = (
        Geom(
            "pedestal",
            "cylinder",
            (0.12,),
            (0, 0, -desc.base_height, 0, 0, -0.25),
            rgba="0.8 0.8 0.82 1",
        ),
        Geom("torso", "box", (0.09, 0.11, 0.09), pos=(0.0, 0.0, -0.16), rgba="0.8 0.8 0.82 1"),
    )
    return LinkNode(name="base", parent=None, origin=np.eye(4), geoms=base_geoms)


def _waist(desc: RobotDescription, left_yaw_origin: np.ndarray) -> LinkNode:
    """The waist link, carrying both shoulder-yaw actuators (their mass and geometry)."""
    waist = desc.joint("waist")
    yaw_act = desc.actuators[desc.joint("left_shoulder_yaw").actuator.model]
    waist_parts = [_link_mass(desc, "waist")]
    yaw_geoms = []
    for side, T in (("left", left_yaw_origin), ("right", mirror_transform(left_yaw_origin))):
        box = (
            np.diag([0.113**2 + 0.0497**2, 0.113**2 + 0.0497**2, 2 * 0.113**2]) * yaw_act.mass / 12
        )
        waist_parts.append(MassProperties(yaw_act.mass, T[:3, 3] + np.array([0, 0, 0.04]), box))
        x, y = T[0, 3], T[1, 3]
        yaw_geoms.append(Geom(f"{side}_yaw_act", "cylinder", (0.056,), (x, y, 0.015, x, y, 0.065)))
    return LinkNode(
        name="waist_link",
        parent="base",
        origin=np.eye(4),
        joint="waist",
        lower=waist.lower,
        upper=waist.upper,
        effort=waist.effort_limit,
        velocity=waist.velocity_limit,
        inertial=combine(waist_parts),
        geoms=(
            Geom("shoulder_bar", "capsule", (0.03,), (0.07, -0.3, 0.0, 0.07, 0.3, 0.0)),
            Geom("head", "box", (0.05, 0.07, 0.05), pos=(0.0, 0.0, 0.12)),
            *yaw_geoms,
        ),
    )


def _arm(
    desc: RobotDescription,
    side: str,
    left_yaw_origin: np.ndarray,
    geoms: dict[str, tuple[Geom, ...]],
) -> list[LinkNode]:
    """One arm's links, shoulder to wrist roll (the right arm mirrors the left)."""
    nodes = []
    parent = "waist_link"
    for i, jname in enumerate(ARM_JOINTS, start=1):
        a, alpha, d, const = dh.DH_ROWS[i]
        if i == 1:
            origin = left_yaw_origin
        else:
            origin = dh.link_transform(a, alpha, d, const + dh.MODEL_TO_DH[i])
        mass = _link_mass(desc, jname)
        link_geoms = tuple(
            Geom(f"{side}_{g.name}", g.type, g.size, g.fromto, g.pos, g.rgba) for g in geoms[jname]
        )
        axis: tuple[float, float, float] = (0.0, 0.0, 1.0)
        if side == "right":
            origin = mirror_transform(origin)
            mass = mass.mirrored()
            link_geoms = tuple(_mirror_geom(g, "right_") for g in geoms[jname])
            axis = (0.0, 0.0, -1.0)
        spec = desc.joint(f"{side}_{jname}")
        sites: tuple[tuple[str, tuple[float, float, float]], ...] = ()
        if jname == "wrist_roll":
            sites = (
                (f"{side}_ee", (0.0, 0.0, 0.0)),
                (f"{side}_tcp", (0.0, 0.0, desc.tcp_offset)),
            )
        name = f"{side}_link{i + 1}"
        nodes.append(
            LinkNode(
                name=name,
                parent=parent,
                origin=origin,
                joint=spec.name,
                axis=axis,
                lower=spec.lower,
                upper=spec.upper,
                effort=spec.effort_limit,
                velocity=spec.velocity_limit,
                inertial=mass,
                geoms=link_geoms,
                sites=sites,
            )
        )
        parent = name
    return nodes
