"""A picture of the cell from a run log's ``/scene`` and ``/tf`` (what Foxglove's 3D panel draws).

``render_scene(log, t, out)`` decodes the logged ``foxglove.SceneUpdate`` and the
``foxglove.FrameTransforms`` nearest to ``t`` with the protobuf schemas stored in the log,
composes every frame's pose in ``world`` and draws each cube and cylinder with matplotlib's 3D
axes. Needs matplotlib (extra ``plot``) and protobuf (``google.protobuf``, extra ``plot``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InvalidInputError

__all__ = ["frame_poses", "render_scene"]


def _decoder(schema: Any) -> Any:
    require("google.protobuf")
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

    files = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for f in files.file:
        pool.Add(f)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(schema.name))


def _matrix(position: Any, orientation: Any) -> NDArray[np.float64]:
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    o = orientation
    T[:3, :3] = Rotation.from_quat([o.x, o.y, o.z, o.w]).as_matrix()
    T[:3, 3] = (position.x, position.y, position.z)
    return T


def frame_poses(transforms: Any) -> dict[str, NDArray[np.float64]]:
    """Every frame's 4x4 pose in ``world`` from one decoded ``FrameTransforms``."""
    local = {
        t.child_frame_id: (t.parent_frame_id, _matrix(t.translation, t.rotation))
        for t in transforms.transforms
    }
    out: dict[str, NDArray[np.float64]] = {"world": np.eye(4)}

    def pose(frame: str, depth: int = 0) -> NDArray[np.float64]:
        if frame in out:
            return out[frame]
        if frame not in local or depth > 64:
            raise InvalidInputError(f"frame {frame!r} is not connected to 'world' in /tf")
        parent, T = local[frame]
        out[frame] = pose(parent, depth + 1) @ T
        return out[frame]

    for frame in local:
        pose(frame)
    return out


def _read(log: Path, t: float) -> tuple[Any, Any]:
    from mcap.reader import make_reader

    scene = tf = None
    best, start = np.inf, 0
    with log.open("rb") as f:
        reader = make_reader(f)
        for schema, _, message in reader.iter_messages(topics=["/scene", "/tf"]):
            if schema is None:
                continue
            if schema.name == "foxglove.SceneUpdate":
                scene = _decoder(schema).FromString(message.data)
                start = message.log_time
            elif scene is not None:
                gap = abs((message.log_time - start) * 1e-9 - t)
                if gap < best:
                    best, tf = gap, (schema, message.data)
    if scene is None or tf is None:
        raise InvalidInputError(
            f"{log} has no /scene and /tf: it was written before run logs carried the 3D scene"
        )
    return scene, _decoder(tf[0]).FromString(tf[1])


def _faces(prim: Any, cube: bool) -> list[NDArray[np.float64]]:
    """The faces of a primitive in its own frame (a cylinder as a 16-sided prism)."""
    sx, sy, sz = prim.size.x / 2, prim.size.y / 2, prim.size.z / 2
    if cube:
        c = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
        idx = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
        return [c[list(i)] for i in idx]
    a = np.linspace(0, 2 * np.pi, 17)[:-1]
    ring = np.column_stack([sx * np.cos(a), sy * np.sin(a)])
    bottom = np.column_stack([ring, np.full(16, -sz)])
    top = np.column_stack([ring, np.full(16, sz)])
    sides = [np.array([bottom[i], bottom[i - 1], top[i - 1], top[i]]) for i in range(16)]
    return [bottom, top, *sides]


def render_scene(log: str | Path, t: float, out: str | Path, *, dpi: int = 110) -> Path:
    """Draw the cell at run time ``t`` (s) from ``log`` into the PNG ``out``; returns ``out``."""
    require("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    scene, transforms = _read(Path(log), t)
    poses = frame_poses(transforms)
    fig = plt.figure(figsize=(9, 7))
    ax = fig.add_subplot(projection="3d")
    for e in scene.entities:
        if e.id == "floor":
            continue
        F = poses.get(e.frame_id)
        if F is None:
            raise InvalidInputError(f"entity {e.id!r}: frame {e.frame_id!r} is not in /tf")
        robot = e.id.startswith("robot/")
        for cube, prims in ((True, e.cubes), (False, e.cylinders)):
            for p in prims:
                T = F @ _matrix(p.pose.position, p.pose.orientation)
                faces = [(T[:3, :3] @ f.T).T + T[:3, 3] for f in _faces(p, cube)]
                rgba = (p.color.r, p.color.g, p.color.b, 0.95 if robot else 0.35)
                col = Poly3DCollection(faces, facecolor=rgba, edgecolor=(0, 0, 0, 0.15), lw=0.3)
                ax.add_collection3d(col, autolim=False)  # fixed limits below
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    ax.set_zlim(0.0, 1.8)
    ax.set_box_aspect((2.4, 2.4, 1.8))
    ax.view_init(elev=28, azim=-150)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(f"{Path(log).name} at t = {t:.2f} s (from /scene and /tf)")
    out = Path(out)
    fig.savefig(out, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return out
