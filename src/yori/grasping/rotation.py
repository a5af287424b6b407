"""The seed's rapid-rotation grasp experiment (Noh, UCLA 2024, Fig. 4.10-4.11) in MuJoCo.

A box is held in the :mod:`.gripper` model; after a short settle the wrist turns it half a turn
about the palm's x axis along a minimum-jerk profile (so the closing axis passes through the
vertical: the load moves from the finger faces onto one finger and back), holds, and turns back.
The squeeze follows one of two controllers:

- ``position``: the fingers are servoed to a fixed closed position past the box's faces (the
  servo saturates at the gripper's rated force) -- position grasping;
- ``law``: the seed's friction-aware law (:func:`.force_law.grip_forces`), re-evaluated every
  1 ms tick from the palm accelerometer, with the coefficient the caller gives it (the true one,
  an estimate, a constant, or a wrong one).

:func:`simulate_rotation` answers how far the box slipped in the grip (mm, largest displacement
of its centre in the palm frame, in the plane of the finger pads), whether it was dropped, and the peak / mean gripper motor
torque and wrist torque, with the time series for plots.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InvalidInputError
from yori.grasping.force_law import SAFETY_FACTOR, grip_forces
from yori.grasping.gripper import (
    FINGER_GAP_OPEN,
    MAX_GRIP_FORCE,
    PINION_RADIUS,
    POSITION_SQUEEZE,
    GripperScene,
    gripper_mjcf,
)

__all__ = ["DROP_MM", "GripOutcome", "Rotation", "simulate_rotation"]

DROP_MM = 25.0
"""A box whose centre left its place in the grip by more than this (half its side) is dropped."""


@dataclass(frozen=True)
class Rotation:
    """Settle, turn by ``angle`` in ``duration`` s (minimum jerk), hold, turn back, hold."""

    angle: float = np.pi
    duration: float = 0.45
    settle: float = 0.3
    hold: float = 0.3

    @property
    def total(self) -> float:
        return self.settle + 2.0 * (self.duration + self.hold)

    def at(self, t: float) -> tuple[float, float]:
        """Wrist angle (rad) and rate (rad/s) at time ``t``."""
        t1 = self.settle
        t2 = t1 + self.duration + self.hold
        if t1 <= t < t1 + self.duration:
            return self._mj(t - t1, 0.0, self.angle)
        if t1 + self.duration <= t < t2:
            return self.angle, 0.0
        if t2 <= t < t2 + self.duration:
            return self._mj(t - t2, self.angle, 0.0)
        return (0.0, 0.0) if t < t1 or t >= t2 + self.duration else (self.angle, 0.0)

    def _mj(self, t: float, a: float, b: float) -> tuple[float, float]:
        s = t / self.duration
        pos = 10 * s**3 - 15 * s**4 + 6 * s**5
        vel = (30 * s**2 - 60 * s**3 + 30 * s**4) / self.duration
        return a + (b - a) * pos, (b - a) * vel


@dataclass(frozen=True)
class GripOutcome:
    slip_mm: float
    dropped: bool
    peak_grip_torque: float
    """Gripper motor torque, N m (squeeze x pinion radius)."""
    mean_grip_torque: float
    peak_wrist_torque: float
    mean_wrist_torque: float
    time: NDArray[np.float64]
    grip_torque: NDArray[np.float64]
    wrist_torque: NDArray[np.float64]
    slip: NDArray[np.float64]
    """Displacement of the box in the grip over time, mm."""


def simulate_rotation(
    mass: float,
    friction: float,
    law_mu: float | None,
    rotation: Rotation | None = None,
    safety_factor: float = SAFETY_FACTOR,
) -> GripOutcome:
    """Hold a ``mass`` kg box of true ``friction`` through the rotation; ``law_mu`` None grasps
    by position, else the friction-aware law runs with that coefficient."""
    mujoco = require("mujoco")
    if mass <= 0.0 or friction <= 0.0 or (law_mu is not None and law_mu <= 0.0):
        raise InvalidInputError(
            f"mass, friction and the law's mu must be positive (got {mass}, {friction}, {law_mu})"
        )
    rot = rotation or Rotation()
    mode = "position" if law_mu is None else "force"
    model = mujoco.MjModel.from_xml_string(gripper_mjcf(GripperScene(mass, friction, mode)))
    data = mujoco.MjData(model)
    ids = _ids(mujoco, model)
    data.qpos[ids["left"]] = data.qpos[ids["right"]] = FINGER_GAP_OPEN  # pads on the faces
    mujoco.mj_forward(model, data)
    ref = _box_in_palm(data, ids)
    steps = round(rot.total / model.opt.timestep)
    t_log, grip, wrist, slip = (np.zeros(steps) for _ in range(4))
    for k in range(steps):
        angle, _rate = rot.at(data.time)
        data.ctrl[ids["wrist_act"]] = angle
        if law_mu is None:
            data.ctrl[ids["squeeze"]] = 2.0 * (FINGER_GAP_OPEN + POSITION_SQUEEZE)
        else:
            imu = data.sensordata[ids["imu"] : ids["imu"] + 3]
            force = grip_forces(mass, law_mu, imu, safety_factor).squeeze
            data.ctrl[ids["squeeze"]] = min(force, MAX_GRIP_FORCE)
        mujoco.mj_step(model, data)
        t_log[k] = data.time
        grip[k] = abs(data.actuator_force[ids["squeeze"]]) * PINION_RADIUS
        wrist[k] = abs(data.actuator_force[ids["wrist_act"]])
        moved = _box_in_palm(data, ids) - ref
        slip[k] = 1000.0 * float(np.hypot(moved[0], moved[2]))  # in the pads' plane
    return GripOutcome(
        float(slip.max()),
        bool(slip[-1] > DROP_MM),
        float(grip.max()),
        float(grip.mean()),
        float(wrist.max()),
        float(wrist.mean()),
        t_log,
        grip,
        wrist,
        slip,
    )


def _ids(mujoco: object, model: object) -> dict[str, int]:
    mj = mujoco
    name = mj.mj_name2id  # type: ignore[attr-defined]
    obj = mj.mjtObj  # type: ignore[attr-defined]
    joint = lambda n: int(model.jnt_qposadr[name(model, obj.mjOBJ_JOINT, n)])  # type: ignore[attr-defined]  # noqa: E731
    sensor = int(model.sensor_adr[name(model, obj.mjOBJ_SENSOR, "imu")])  # type: ignore[attr-defined]
    return {
        "left": joint("left"),
        "right": joint("right"),
        "imu": sensor,
        "squeeze": int(name(model, obj.mjOBJ_ACTUATOR, "squeeze")),
        "wrist_act": int(name(model, obj.mjOBJ_ACTUATOR, "wrist")),
        "palm": int(name(model, obj.mjOBJ_BODY, "palm")),
        "box": int(name(model, obj.mjOBJ_BODY, "box")),
    }


def _box_in_palm(data: object, ids: dict[str, int]) -> NDArray[np.float64]:
    d = data
    p, b = ids["palm"], ids["box"]
    rot = np.asarray(d.xmat[p]).reshape(3, 3)  # type: ignore[attr-defined]
    return rot.T @ (np.asarray(d.xpos[b]) - np.asarray(d.xpos[p]))  # type: ignore[attr-defined]
