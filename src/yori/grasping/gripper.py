"""A two-finger parallel gripper on a wrist, holding a box by friction alone, in MuJoCo.

The MJCF (:func:`gripper_mjcf`): a wrist hinge (axis x, a stiff position servo) carrying the palm;
two finger slide joints closing along the palm's y axis, coupled by a joint equality (a parallel
gripper's rack and pinion), squeezed by one actuator of gear 2 (its force is each finger's squeeze:
one drive closing two coupled fingers puts half its joint force on each) -- a force (motor) actuator for the
friction-aware law or a position servo for position grasping; flat finger pads; a free box
between them, held by nothing but contact friction. Contacts use elliptic friction cones, a high
``impratio`` (stiff friction against soft normals), ``noslip`` iterations, and soft-contact
parameters given directly as stiffness and damping (``solref -20000 -2000``, ``solimp``
0.95-0.99): the pads sink about 0.7 mm into the box at a 100 N squeeze, and the friction's
velocity damping (0.5 ms) keeps its creep under a load inside the cone to a fraction of a
millimetre over the whole experiment (MuJoCo's default time-constant form, 4 ms, lets a gripped
box creep ~8 mm through a half turn at any squeeze). The box stays only while the grip's friction
cone holds its load. The pads are spheres (one contact each), so a tilt of the box between them
cannot wedge it and spend the friction on an internal couple. The box has the higher contact priority, so its
friction -- its SMDRA material's measured coefficient -- is the contact's.

An accelerometer at the grasp centre on the palm is the gripper's IMU (:mod:`.force_law`).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "BOX_HALF",
    "FINGER_GAP_OPEN",
    "MAX_GRIP_FORCE",
    "PINION_RADIUS",
    "WRIST_OFFSET",
    "GripperScene",
    "gripper_mjcf",
]

BOX_HALF = 0.025
"""Half side of the box, m (a 5 cm cube)."""
WRIST_OFFSET = 0.08
"""Distance from the wrist axis to the grasp centre, m."""
FINGER_GAP_OPEN = 0.002
"""Clearance of each pad from the box at joint zero, m."""
MAX_GRIP_FORCE = 100.0
"""Rated squeeze per finger, N (the force actuator's and the position servo's limit)."""
PINION_RADIUS = 0.01
"""Pinion radius of the finger drive, m: gripper motor torque = squeeze x radius (assumption)."""
POSITION_KP = 20000.0
"""Position-grasp servo stiffness, N/m (on twice the finger travel, the actuator's length)."""
PAD_RADIUS = 0.008
"""Radius of the sphere pads, m."""
POSITION_SQUEEZE = 0.006
"""How far past the box faces the position grasp commands the fingers, m."""


@dataclass(frozen=True)
class GripperScene:
    """What the gripper model holds: the box's mass and friction, and the squeeze mode."""

    mass: float
    friction: float
    mode: str = "force"
    """``force``: a motor on the fingers (the friction-aware law); ``position``: a servo."""


def _squeeze_actuator(mode: str) -> str:
    """The finger drive: a motor (the friction-aware law's force) or a position servo."""
    if mode == "force":
        return (
            f'<motor name="squeeze" joint="left" gear="2" ctrlrange="0 {MAX_GRIP_FORCE}" '
            'ctrllimited="true"/>'
        )
    return (
        f'<position name="squeeze" joint="left" gear="2" kp="{POSITION_KP}" '
        f'kv="{POSITION_KP * 0.01}" ctrlrange="-0.02 0.1" '
        f'forcerange="-{MAX_GRIP_FORCE} {MAX_GRIP_FORCE}" forcelimited="true"/>'
    )


def _finger(side: str, sign: float) -> str:
    """One finger body: a slide joint closing toward the box and its sphere pad."""
    b, off, gap, pad = BOX_HALF, WRIST_OFFSET, FINGER_GAP_OPEN, PAD_RADIUS
    axis = "0 -1 0" if sign > 0 else "0 1 0"
    return f"""
        <body name="{side}_finger">
          <joint name="{side}" type="slide" axis="{axis}" range="-0.01 0.05" damping="2"/>
          <geom name="{side}_pad" type="sphere" size="{pad}"
                pos="0 {sign * (b + gap + pad):.4f} {-(off - 0.02):.4f}" mass="0.03"
                friction="0.01 0.001 0.0001"/>
        </body>"""


def _box(scene: GripperScene) -> str:
    """The free box between the pads (its friction wins the contacts: priority 1)."""
    b = BOX_HALF
    return f"""
    <body name="box" pos="0 0 {0.4 - WRIST_OFFSET:.4f}">
      <freejoint name="box"/>
      <geom name="box" type="box" size="{b} {b} {b}" mass="{scene.mass}" priority="1"
            friction="{scene.friction} 0.005 0.0001" rgba="0.7 0.5 0.3 1"/>
    </body>"""


def gripper_mjcf(scene: GripperScene) -> str:
    """The MJCF text of the gripper, wrist and box (module docstring)."""
    off = WRIST_OFFSET
    return f"""
<mujoco model="friction_grip">
  <option timestep="0.001" cone="elliptic" impratio="10" integrator="implicitfast"
          noslip_iterations="20"/>
  <default>
    <geom solref="-20000 -2000" solimp="0.95 0.99 0.001" condim="3"/>
  </default>
  <worldbody>
    <body name="wrist" pos="0 0 0.4">
      <joint name="wrist" type="hinge" axis="1 0 0" damping="0.05" armature="0.01"/>
      <geom type="cylinder" size="0.02 0.03" euler="0 90 0" mass="0.3" contype="0"
            conaffinity="0"/>
      <body name="palm" pos="0 0 -0.02">
        <geom type="box" size="0.02 0.06 0.01" mass="0.2" contype="0" conaffinity="0"/>
        <site name="imu" pos="0 0 {-(off - 0.02):.4f}" size="0.004"/>{_finger("left", 1.0)}{
        _finger("right", -1.0)
    }
      </body>
    </body>{_box(scene)}
  </worldbody>
  <equality>
    <joint joint1="right" joint2="left" polycoef="0 1 0 0 0" solref="0.002 1"/>
  </equality>
  <actuator>
    {_squeeze_actuator(scene.mode)}
    <position name="wrist" joint="wrist" kp="400" kv="8" forcerange="-40 40"
              forcelimited="true"/>
  </actuator>
  <sensor>
    <accelerometer name="imu" site="imu"/>
  </sensor>
</mujoco>
"""
