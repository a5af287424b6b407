"""A simulated RGB-D camera that looks at an object before the grasp, and the estimate it feeds.

:func:`render_object` builds a MuJoCo scene of a box of an SMDRA material (its texture: a patch
of one of the dataset's samples of that material; the floor: SMDRA's tile background) and renders
it from a camera above (MuJoCo's offscreen renderer; ``MUJOCO_GL=egl`` on a machine without a
display): colour, depth in metres and the box's pixel mask (segmentation render).
:func:`estimate_friction` turns that view into the estimator's coefficient for the grasp: the
image as a model input (RGB in [0, 1], depth standardised over its valid pixels, resampled to the
model's size) through the shipped dense model, and a low quantile (10 %) of its friction map over
the box's pixels.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import MissingExtraError
from yori.learning.materials import material

__all__ = ["ObjectView", "estimate_friction", "render_object", "save_view", "view_input"]

VIEW_SIZE = 128
"""Rendered image side, pixels."""
CAMERA_HEIGHT = 0.15
"""Camera height above the box's top face, m."""


@dataclass(frozen=True)
class ObjectView:
    rgb: NDArray[np.uint8]
    """(H, W, 3) colour."""
    depth: NDArray[np.float32]
    """(H, W) metres from the camera."""
    mask: NDArray[np.bool_]
    """(H, W) pixels of the object."""


def _scene_xml(texture: Path, tile: Path, half: float) -> str:
    return f"""
<mujoco model="look">
  <visual><global offwidth="{VIEW_SIZE}" offheight="{VIEW_SIZE}"/>
    <headlight ambient="0.55 0.55 0.55" diffuse="0.45 0.45 0.45" specular="0 0 0"/></visual>
  <asset>
    <texture name="obj" type="2d" file="{texture.as_posix()}"/>
    <texture name="tile" type="2d" file="{tile.as_posix()}"/>
    <material name="obj" texture="obj" texrepeat="1 1" texuniform="false" specular="0"/>
    <material name="tile" texture="tile" texrepeat="6 6" specular="0"/>
  </asset>
  <worldbody>
    <geom name="floor" type="plane" size="0.3 0.3 0.01" material="tile"/>
    <geom name="object" type="box" size="{half} {half} {half}" pos="0 0 {half}" material="obj"/>
    <camera name="look" pos="0 0 {2 * half + CAMERA_HEIGHT}" fovy="45"/>
  </worldbody>
</mujoco>
"""


def render_object(material_name: str, half: float = 0.025) -> ObjectView:
    """Render a cube of ``half`` side / 2 (m) of the SMDRA material from above."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    mujoco = require("mujoco")
    mat = material(material_name)
    tile = material("tile").texture
    model = mujoco.MjModel.from_xml_string(_scene_xml(mat.texture, tile, half))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    try:
        renderer = mujoco.Renderer(model, VIEW_SIZE, VIEW_SIZE)
    except Exception as exc:  # the GL context: no EGL / OSMesa here
        raise MissingExtraError("mujoco offscreen rendering (MUJOCO_GL=egl)", "sim") from exc
    try:
        renderer.update_scene(data, camera="look")
        rgb = renderer.render().copy()
        renderer.enable_depth_rendering()
        renderer.update_scene(data, camera="look")
        depth = renderer.render().astype(np.float32)
        renderer.disable_depth_rendering()
        renderer.enable_segmentation_rendering()
        renderer.update_scene(data, camera="look")
        seg = renderer.render()
        renderer.disable_segmentation_rendering()
    finally:
        renderer.close()
    box_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "object")
    return ObjectView(rgb, depth, seg[..., 0] == box_id)


def view_input(view: ObjectView, size: int) -> tuple[NDArray[np.float32], NDArray[np.bool_]]:
    """The view as a (4, size, size) model input and the object's mask at that size."""
    from yori.learning.smdra_scenes import resize_scene

    image_mod = require("PIL.Image")
    depth = view.depth.astype(np.float32)
    valid = depth > 0
    if valid.any():
        v = depth[valid]
        depth = np.where(valid, (depth - v.mean()) / (v.std() + 1e-6), 0.0).astype(np.float32)
    scene = np.concatenate([view.rgb.astype(np.float32) / 255.0, depth[..., None]], axis=2)
    mask = np.asarray(
        image_mod.fromarray(view.mask.astype(np.uint8)).resize(
            (size, size), image_mod.Resampling.NEAREST
        ),
        dtype=bool,
    )
    return resize_scene(scene, size), mask


def estimate_friction(view: ObjectView, model: Any | None = None, quantile: float = 0.1) -> float:
    """The estimator's coefficient of the viewed object (``model``: a
    :class:`~yori.learning.dense.DenseModel`; default the shipped one)."""
    if model is None:
        from yori.learning.shipped import load_shipped

        model = load_shipped()
    image, mask = view_input(view, model.size)
    return float(model.region_friction(image, mask, quantile))


def save_view(view: ObjectView, rgb_path: Path, depth_path: Path) -> None:
    """Write the view as a colour PNG and a 16-bit depth PNG in millimetres (the layout
    ``yori-cli friction estimate`` reads, like SMDRA's)."""
    image_mod = require("PIL.Image")
    image_mod.fromarray(view.rgb).save(rgb_path)
    mm = np.clip(view.depth * 1000.0, 0, 65535).astype(np.uint16)
    image_mod.fromarray(mm).save(depth_path)
