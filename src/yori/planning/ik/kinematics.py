"""The kinematics seam the numerical IK runs on, and its DH implementation.

:class:`Kinematics` is the shape of :class:`yori.robot.model.RobotModel` that IK needs: ``nq``,
``fk(q, frame) -> 4x4`` and ``jacobian(q, frame) -> 6 x nq`` (``[linear; angular]``, body-frame
axes, at the frame origin), with ``q`` the 11 joints in the model convention and frames
``left_ee``, ``left_tcp``, ``right_ee``, ``right_tcp``. :class:`DHKinematics` implements it from
the seed's DH chain (:mod:`yori.robot.dh`), so IK works (and is tested) without pinocchio models.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import UnknownNameError
from yori.planning.ik.limits import TCP_OFFSET, chain_indices
from yori.robot.dh import DH_ROWS, MIRROR, MODEL_TO_DH, fk_dh, link_transform

__all__ = ["FRAMES", "DHKinematics", "Kinematics", "split_frame"]

FRAMES: tuple[str, ...] = ("left_ee", "left_tcp", "right_ee", "right_tcp")


class Kinematics(Protocol):
    """What numerical IK needs from a robot model (RobotModel satisfies it)."""

    @property
    def nq(self) -> int: ...

    def fk(self, q: ArrayLike, frame: str) -> NDArray[np.float64]: ...

    def jacobian(self, q: ArrayLike, frame: str) -> NDArray[np.float64]: ...


def split_frame(frame: str) -> tuple[str, str]:
    """'left_tcp' -> ('left', 'tcp'); unknown names raise :class:`UnknownNameError`."""
    if frame not in FRAMES:
        raise UnknownNameError("frame", frame, FRAMES)
    arm, local = frame.split("_", 1)
    return arm, local


def _tool(local: str, tcp_offset: float) -> float:
    return tcp_offset if local == "tcp" else 0.0


class DHKinematics:
    """11-joint FK/Jacobians (model convention) from the DH chain; right arm by mirroring."""

    def __init__(self, tcp_offset: float = TCP_OFFSET) -> None:
        self.tcp_offset = float(tcp_offset)

    @property
    def nq(self) -> int:
        return 11

    def chain_theta(self, q: ArrayLike, arm: str) -> NDArray[np.float64]:
        """The 6 DH angles of ``arm``'s chain at the 11-joint model configuration ``q``."""
        qq = np.asarray(q, dtype=float)
        return qq[list(chain_indices(arm))] + MODEL_TO_DH

    def fk(self, q: ArrayLike, frame: str) -> NDArray[np.float64]:
        arm, local = split_frame(frame)
        T = fk_dh(arm, self.chain_theta(q, arm))
        d = _tool(local, self.tcp_offset)
        if d:
            T = T.copy()
            T[:3, 3] += d * T[:3, 2]
        return T

    def jacobian(self, q: ArrayLike, frame: str) -> NDArray[np.float64]:
        arm, local = split_frame(frame)
        th = self.chain_theta(q, arm)
        if arm == "right":
            th[0] = -th[0]
        J6 = _left_jacobian(th, _tool(local, self.tcp_offset))
        if arm == "right":
            S = MIRROR[:3, :3]
            J6 = np.vstack([S @ J6[:3], -S @ J6[3:]])  # angular velocity is a pseudovector
            J6[:, 0] = -J6[:, 0]  # the waist enters the mirrored chain with the opposite sign
        J = np.zeros((6, self.nq))
        J[:, list(chain_indices(arm))] = J6
        return J


def _left_jacobian(theta: NDArray[np.float64], tool: float) -> NDArray[np.float64]:
    """Geometric Jacobian of the left chain at DH angles ``theta``, point ``tool`` along z6."""
    frames = []
    T = np.eye(4)
    for i, (a, alpha, d, const) in enumerate(DH_ROWS):
        T = T @ link_transform(a, alpha, d, theta[i] + const)
        frames.append(T)
    p = frames[-1][:3, 3] + tool * frames[-1][:3, 2]
    J = np.zeros((6, 6))
    for i, F in enumerate(frames):
        z, o = F[:3, 2], F[:3, 3]
        J[:3, i] = np.cross(z, p - o)
        J[3:, i] = z
    return J
