"""`SceneChannels`: the 3D channels of a run log (``/scene`` once, ``/tf`` at ``tf_rate``).

``RunLog`` hands it every joint state and every logged object pose; it keeps the frame tree
(:class:`~yori.telemetry.scene.FrameTree`) current and writes ``foxglove.FrameTransforms`` when
one is due, by the samples' own ``t`` (as every downsampled channel).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from yori.hardware.backend import JointState
from yori.telemetry.downsample import Downsampler
from yori.telemetry.scene import CellScene, FrameTree

__all__ = ["SceneChannels"]

Put = Callable[[str, float, int, bytes], bool]


class SceneChannels:
    def __init__(self, scene: CellScene, tf_rate: float) -> None:
        if not tf_rate > 0:
            from yori.exceptions import InvalidInputError

            raise InvalidInputError(f"tf_rate must be positive, got {tf_rate}")
        self.scene = scene
        self.tree = FrameTree(scene)
        self._down = Downsampler(1.0 / tf_rate)
        self._encoder: Any = None

    def start(self, stream: Any, put: Put, ns: int) -> None:
        """Declare both channels on ``stream`` and write the static scene at ``ns`` (t = 0)."""
        from yori.telemetry.foxglove_wire import TransformEncoder, protobuf_channel
        from yori.telemetry.scene import scene_update

        stream.declare("/scene", protobuf_channel("SceneUpdate"))
        stream.declare("/tf", protobuf_channel("FrameTransforms"))
        self._encoder = TransformEncoder(self.tree.pairs)
        put("/scene", 0.0, ns, scene_update(self.scene, ns))

    def joint_state(self, state: JointState, ns: int, put: Put) -> None:
        if self._encoder is None or not self._down.due("/tf", state.t):
            return
        self.tree.set_joints(state.q)
        put("/tf", state.t, ns, self._encoder.encode(ns, self.tree.values))

    def object_pose(self, name: str, message: Mapping[str, Any]) -> None:
        """A logged ``foxglove.PoseInFrame`` message of a body (world frame)."""
        if message.get("frame_id") != "world":
            return
        p, o = message["pose"]["position"], message["pose"]["orientation"]
        self.tree.set_body(name, (p["x"], p["y"], p["z"], o["x"], o["y"], o["z"], o["w"]))
