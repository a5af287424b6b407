"""Named frames of the kitchen: world poses that recipes, planners and the executor refer to.

A frame is named ``"<owner>.<frame>"`` (``deep_fryer.basket_mount``, ``shelf.slot_1``,
``tongs.grasp``). Its orientation encodes how a tool point (the arm's ``tcp``) arrives there:
the frame's **z axis is the approach direction** (the direction the tool point moves along to
reach the frame, e.g. ``(0, 0, -1)`` for "from above"), and its x axis is the owner's
x axis (a module's x points away from the robot) made orthogonal to z. A tcp pose equal to the
frame pose therefore means "tool axis along the approach".

In MJCF every frame is a site named :func:`site_name` of the frame (dots are not used in the
generated MJCF names so that the name survives MuJoCo's ``prefix`` attachment rules).
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "SITE_SEPARATOR",
    "Frame",
    "FrameKind",
    "frame_name",
    "frame_rotation",
    "quat_from_matrix",
    "rot_z",
    "site_name",
]

#: What replaces the ``.`` of a frame name in MJCF names (``a.b`` -> ``a__b``).
SITE_SEPARATOR = "__"

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


class FrameKind(enum.StrEnum):
    """What a frame is for (the executor and the checks treat kinds differently)."""

    SLOT = "slot"  # a resting place for an object or tool on a surface (its bottom goes here)
    MOUNT = "mount"  # where a tool/vessel is seated in an appliance (basket, pan, pot)
    HANDLE = "handle"  # a grasp point on a tool or object (the tcp goes here when latched)
    DROP = "drop"  # a point above a vessel where a held object is released
    OUTLET = "outlet"  # where an appliance delivers (spice outlet, processor chute)
    TOOL = "tool"  # a tool-rack holder (tool is parked here)
    WORK = "work"  # a working point (cooking surface, grill, tray slot)


def site_name(frame: str) -> str:
    """MJCF site name of a frame: ``"deep_fryer.drop"`` -> ``"deep_fryer__drop"``.

    The mapping is one-to-one because layout names may not contain ``.`` or ``__``.
    """
    return frame.replace(".", SITE_SEPARATOR)


def frame_name(owner: str, local: str) -> str:
    """Full frame name of frame ``local`` offered by ``owner``."""
    return f"{owner}.{local}"


def rot_z(yaw: float) -> NDArray[np.float64]:
    """Rotation matrix about z."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def frame_rotation(
    approach: NDArray[np.float64],
    x_hint: NDArray[np.float64],
    fallback: NDArray[np.float64] | None = None,
) -> NDArray[np.float64]:
    """Rotation whose z is ``approach`` and whose x is ``x_hint`` made orthogonal to it.

    When the approach is along the hint, ``fallback`` (the owner's z axis, default world z) is
    used instead: a frame approached along the owner's x gets its x axis pointing up.
    """
    z = approach / np.linalg.norm(approach)
    x = x_hint - np.dot(x_hint, z) * z
    if np.linalg.norm(x) < 1e-6:
        alt = np.array([0.0, 0.0, 1.0]) if fallback is None else fallback
        x = alt - np.dot(alt, z) * z
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def quat_from_matrix(R: NDArray[np.float64]) -> Quat:
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix (canonical: components
    within 1e-12 of zero are zero and the first nonzero one is positive, so a half turn -- w
    zero up to rounding -- has one spelling whatever the floating-point noise)."""
    m = np.asarray(R, dtype=float)
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0.0:
        s = 2.0 * math.sqrt(tr + 1.0)
        q = (0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = ((m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s)
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = ((m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = ((m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s)
    arr = np.array(q) / np.linalg.norm(q)
    arr[np.abs(arr) < 1e-12] = 0.0
    if arr[np.flatnonzero(arr)[0]] < 0.0:
        arr = -arr
    return (float(arr[0]), float(arr[1]), float(arr[2]), float(arr[3]))


def _matrix_from_quat(q: Quat) -> NDArray[np.float64]:
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True, slots=True)
class Frame:
    """A named frame in the world (metres, unit quaternion w-x-y-z).

    ``movable`` frames belong to tools and objects and are given at their initial pose.
    """

    name: str
    owner: str
    kind: FrameKind
    position: Vec3
    quaternion: Quat
    movable: bool = False
    description: str = ""

    @property
    def site(self) -> str:
        """The MJCF site name of this frame."""
        return site_name(self.name)

    @property
    def rotation(self) -> NDArray[np.float64]:
        """3x3 rotation (columns: frame axes in the world)."""
        return _matrix_from_quat(self.quaternion)

    @property
    def approach(self) -> NDArray[np.float64]:
        """Unit approach direction in the world (the frame's z axis)."""
        return self.rotation[:, 2].copy()

    def matrix(self) -> NDArray[np.float64]:
        """4x4 homogeneous world pose."""
        T = np.eye(4)
        T[:3, :3] = self.rotation
        T[:3, 3] = self.position
        return T
