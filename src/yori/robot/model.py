"""Kinematics and dynamics of the dual-arm robot (pinocchio underneath).

All quantities are in the body (torso) frame, the root of the URDF: x forward, y left, z up.
Joint vectors have the 11 joints in description order (waist, left 1-5, right 1-5), model
convention. Frames: ``left_ee`` / ``right_ee`` (DH frame 6, eq. 2.8) and ``left_tcp`` /
``right_tcp`` (the tool point 0.15 m along the tool axis), plus every link name.

A payload is a point mass rigidly attached at an arm's tool point: ``model.with_payload(...)``
returns a new model whose RNEA includes it (what TOPP-RA's torque limits and the
inverse-dynamics controller need).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import UnknownNameError
from yori.robot.description import ARMS, RobotDescription, load_description
from yori.robot.paths import model_dir

__all__ = ["RobotModel"]

FloatArray = NDArray[np.float64]


class RobotModel:
    """FK, Jacobians, mass matrix, Coriolis/gravity and RNEA for the 11-joint robot."""

    def __init__(
        self,
        model: pin.Model,
        description: RobotDescription,
        payloads: Mapping[str, float] | None = None,
    ) -> None:
        self.model = model
        self.data = model.createData()
        self.description = description
        self.payloads: dict[str, float] = dict(payloads or {})
        self._frame_ids: dict[str, int] = {
            model.frames[i].name: i for i in range(len(model.frames))
        }
        self._lower = np.tril_indices(model.nv, -1)

    # construction ------------------------------------------------------------------------
    @classmethod
    def load(
        cls, payloads: Mapping[str, float] | None = None, armature: bool = False
    ) -> RobotModel:
        """The packaged robot; ``payloads`` maps arm -> kg at its tool point.

        ``armature=True`` adds each actuator's reflected rotor inertia to the mass matrix (what
        the simulation does when its rotor-inertia option is on).
        """
        desc = load_description()
        model = pin.buildModelFromUrdf(str(model_dir(desc.name) / "robot.urdf"))
        if armature:
            model.armature = np.array([j.actuator.armature for j in desc.joints])
        robot = cls(model, desc)
        for arm, mass in (payloads or {}).items():
            robot = robot.with_payload(arm, mass)
        return robot

    def with_payload(
        self,
        arm: str,
        mass: float,
        offset: ArrayLike = (0.0, 0.0, 0.0),
        inertia: ArrayLike | None = None,
    ) -> RobotModel:
        """A copy with a payload of ``mass`` kg at ``arm``'s tool point (+ ``offset`` in it):
        a point mass, or a body with ``inertia`` (3x3 about its centre, tool-point axes)."""
        if arm not in ARMS:
            raise UnknownNameError("arm", arm, ARMS)
        model = self.model.copy()
        frame = model.frames[self._frame_ids[f"{arm}_tcp"]]
        placement = frame.placement * pin.SE3(np.eye(3), np.asarray(offset, dtype=float))
        rotational = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
        R = frame.placement.rotation  # tool-point axes -> the parent joint's
        point = pin.Inertia(float(mass), placement.translation, R @ rotational @ R.T)
        model.inertias[frame.parentJoint] = model.inertias[frame.parentJoint] + point
        payloads = dict(self.payloads)
        payloads[arm] = payloads.get(arm, 0.0) + float(mass)
        return RobotModel(model, self.description, payloads)

    # facts -------------------------------------------------------------------------------
    @property
    def nq(self) -> int:
        return int(self.model.nq)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.description.joint_names

    def frame_id(self, frame: str) -> int:
        fid = self._frame_ids.get(frame)
        if fid is None:
            raise UnknownNameError("frame", frame, self._frame_ids)
        return fid

    # kinematics --------------------------------------------------------------------------
    def fk(self, q: ArrayLike, frame: str) -> FloatArray:
        """Pose of ``frame`` in the body frame as a 4x4 matrix."""
        fid = self.frame_id(frame)
        qv = np.asarray(q, dtype=float)
        pin.forwardKinematics(self.model, self.data, qv)
        return np.array(pin.updateFramePlacement(self.model, self.data, fid).homogeneous)

    def jacobian(self, q: ArrayLike, frame: str) -> FloatArray:
        """6 x 11 Jacobian [linear; angular] at the frame origin, body-frame axes."""
        fid = self.frame_id(frame)
        qv = np.asarray(q, dtype=float)
        return np.array(
            pin.computeFrameJacobian(
                self.model, self.data, qv, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
            )
        )

    def jacobian_dot_times_v(self, q: ArrayLike, dq: ArrayLike, frame: str) -> FloatArray:
        """``Jdot dq`` (classical acceleration bias) of ``frame``, body-frame axes."""
        fid = self.frame_id(frame)
        qv, vv = np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
        pin.forwardKinematics(self.model, self.data, qv, vv, np.zeros(self.nq))
        acc = pin.getFrameClassicalAcceleration(
            self.model, self.data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
        )
        return np.array(acc.vector)

    # dynamics ----------------------------------------------------------------------------
    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Joint-space inertia matrix M(q) (symmetric).

        CRBA fills the upper triangle; the lower one is its mirror. Each entry is the upper
        triangle's plus 0.0, as ``triu(M) + triu(M, 1).T`` gave it (a signed zero comes out
        +0.0), through precomputed indices: numpy's ``triu`` costs more than the CRBA."""
        M = np.array(pin.crba(self.model, self.data, np.asarray(q, dtype=float)))
        lower = self._lower
        M[lower] = M.T[lower]
        M += 0.0
        return M

    def gravity(self, q: ArrayLike) -> FloatArray:
        """Gravity torques g(q)."""
        return np.array(
            pin.computeGeneralizedGravity(self.model, self.data, np.asarray(q, dtype=float))
        )

    def nonlinear(self, q: ArrayLike, dq: ArrayLike) -> FloatArray:
        """Coriolis, centrifugal and gravity torques ``C(q, dq) dq + g(q)``."""
        return np.array(
            pin.nonLinearEffects(
                self.model, self.data, np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
            )
        )

    def coriolis_matrix(self, q: ArrayLike, dq: ArrayLike) -> FloatArray:
        """The Coriolis matrix C(q, dq) with ``C dq`` the velocity-product torques."""
        return np.array(
            pin.computeCoriolisMatrix(
                self.model, self.data, np.asarray(q, dtype=float), np.asarray(dq, dtype=float)
            )
        )

    def rnea(self, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> FloatArray:
        """Inverse dynamics ``M ddq + C dq + g`` (pinocchio adds armature ddq when it is set)."""
        qv, vv, av = (np.asarray(x, dtype=float) for x in (q, dq, ddq))
        return np.array(pin.rnea(self.model, self.data, qv, vv, av))

    def rnea_many(self, q: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> FloatArray:
        """:meth:`rnea` of each row of the (N, nq) arrays ``q``, ``dq``, ``ddq``: (N, nq)."""
        Q, V, A = (np.ascontiguousarray(x, dtype=float) for x in (q, dq, ddq))
        m, data = self.model, self.data
        return np.array([pin.rnea(m, data, a, b, c) for a, b, c in zip(Q, V, A, strict=True)])
