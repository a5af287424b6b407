"""SMDRA as whole scenes with per-pixel labels, for the seed's dense models (seed 4.2-4.3).

The seed's U-Net and TransUNet take the whole RGB-D image and answer a friction coefficient per
pixel (and, for the dataset check of Table 4.2, a material class per pixel). Each scene here is
resampled to ``size`` x ``size`` (RGB bilinear in [0, 1], depth standardised per scene as in
:func:`yori.learning.smdra.read_scene`, then nearest-resampled so invalid zeros stay zeros) with
its annotation polygons rasterised at that size:

- ``classes`` (N, S, S) int64: 0 for the unannotated tile background, else 1 + the index of the
  material code in :data:`yori.learning.smdra.MATERIALS` (plastic included: it is segmented
  though never measured);
- ``friction`` (N, S, S) float32 and ``measured`` (N, S, S) bool: the annotation's own measured
  coefficient where a measured sample lies (plastic and background are not measured, so the
  regression loss and score leave them out).

Only scenes with at least one measured sample are kept, so the scene split of
:meth:`SurfacePatches.split` and :meth:`SceneSet.split` with the same seed hold the same scenes.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.learning.smdra import MATERIALS, dataset_path, read_scene, split_scenes

__all__ = ["CLASS_NAMES", "SCENE_SIZE", "Region", "SceneSet", "load_scenes", "resize_scene"]

SCENE_SIZE = 64
"""Side (pixels) the dense models are trained at (the seed: 512; CPU-sized here)."""
CLASS_NAMES: tuple[str, ...] = ("tile", *MATERIALS.values())
"""Segmentation classes: the background, then SMDRA's materials in category order."""


@dataclass(frozen=True)
class Region:
    """One annotated sample of a scene: its scene index, material, measured mu (None for
    plastic) and its box in the original image (x, y, w, h pixels)."""

    scene: int
    material: str
    friction: float | None
    box: tuple[float, float, float, float]
    mask: NDArray[np.bool_]
    """(S, S) pixels of the sample at the set's size."""


@dataclass(frozen=True)
class SceneSet:
    """Resampled RGB-D scenes with per-pixel class and friction labels (module docstring)."""

    images: NDArray[np.float32]
    """(N, 4, S, S): R, G, B in [0, 1], standardised depth."""
    classes: NDArray[np.int64]
    friction: NDArray[np.float32]
    measured: NDArray[np.bool_]
    names: NDArray[np.str_]
    """(N,) scene ids, as :attr:`SurfacePatches.scene`."""
    regions: tuple[Region, ...]
    root: Path
    """The dataset folder (the small CNN re-reads full-resolution scenes from it)."""

    def __len__(self) -> int:
        return len(self.names)

    def subset(self, index: NDArray[np.intp]) -> SceneSet:
        remap = {int(old): new for new, old in enumerate(index)}
        regions = tuple(
            Region(remap[r.scene], r.material, r.friction, r.box, r.mask)
            for r in self.regions
            if r.scene in remap
        )
        return SceneSet(
            self.images[index],
            self.classes[index],
            self.friction[index],
            self.measured[index],
            self.names[index],
            regions,
            self.root,
        )

    def split(self, seed: int = 0) -> tuple[SceneSet, SceneSet, SceneSet]:
        """Train / validation / test by scene, 8:1:1 (the same scenes as the patches' split)."""
        parts = split_scenes(self.names.tolist(), seed)
        a, b, c = (self.subset(np.flatnonzero(np.isin(self.names, part))) for part in parts)
        return a, b, c


def resize_scene(scene: NDArray[np.float32], size: int) -> NDArray[np.float32]:
    """A :func:`read_scene` (H, W, 4) array as a (4, size, size) model input: colour bilinear,
    depth nearest (invalid zeros stay zeros)."""
    image_mod = require("PIL.Image")
    rs = image_mod.Resampling
    chans = [
        np.asarray(
            image_mod.fromarray(np.ascontiguousarray(scene[..., k])).resize(
                (size, size), rs.BILINEAR if k < 3 else rs.NEAREST
            )
        )
        for k in range(4)
    ]
    return np.stack(chans).astype(np.float32)


def load_scenes(path: str | Path | None = None, size: int = SCENE_SIZE) -> SceneSet:
    """Every scene of the SMDRA copy at ``path`` (default ``$YORI_SMDRA``) that has a measured
    sample, at ``size`` x ``size`` with per-pixel labels."""
    root = dataset_path(path)
    data = json.loads((root / "RGBDF.json").read_text())
    names = {im["id"]: im["file_name"] for im in data["images"]}
    codes = {c["id"]: c["name"] for c in data["categories"]}
    order = {code: k + 1 for k, code in enumerate(MATERIALS)}
    by_scene: dict[str, list[dict]] = {}
    for ann in data["annotations"]:
        name = names[ann["image_id"]]
        if name.startswith("image_IR_"):
            by_scene.setdefault(name, []).append(ann)
    images: list[NDArray[np.float32]] = []
    classes: list[NDArray[np.int64]] = []
    friction: list[NDArray[np.float32]] = []
    measured: list[NDArray[np.bool_]] = []
    ids: list[str] = []
    regions: list[Region] = []
    for name in sorted(by_scene):
        anns = by_scene[name]
        if all(a["friction_coeff"].get(str(a["category_id"])) is None for a in anns):
            continue
        scene = read_scene(root / name, root / name.replace("_IR_", "_DEPTH_"))
        rows, cols = scene.shape[:2]
        cls = np.zeros((size, size), np.int64)
        mu = np.zeros((size, size), np.float32)
        ok = np.zeros((size, size), bool)
        for ann in anns:
            mask = _rasterise(ann["segmentation"], cols, rows, size)
            code = codes[ann["category_id"]]
            value = ann["friction_coeff"].get(str(ann["category_id"]))
            cls[mask] = order.get(code, 0)
            if value is not None:
                mu[mask], ok[mask] = float(value), True
            else:
                ok[mask] = False
            regions.append(
                Region(len(ids), MATERIALS.get(code, code), value, tuple(ann["bbox"]), mask)
            )
        images.append(resize_scene(scene, size))
        classes.append(cls)
        friction.append(mu)
        measured.append(ok)
        ids.append(name.removeprefix("image_IR_").removesuffix(".png"))
    return SceneSet(
        np.stack(images),
        np.stack(classes),
        np.stack(friction),
        np.stack(measured),
        np.asarray(ids),
        tuple(regions),
        root,
    )


def _rasterise(polygons: list[list[float]], cols: int, rows: int, size: int) -> NDArray[np.bool_]:
    """A COCO polygon list (original pixel coordinates) filled at ``size`` x ``size``."""
    image_mod = require("PIL.Image")
    draw_mod = require("PIL.ImageDraw")
    canvas = image_mod.new("L", (size, size), 0)
    pen = draw_mod.Draw(canvas)
    sx, sy = size / cols, size / rows
    for poly in polygons:
        pts = [(poly[k] * sx, poly[k + 1] * sy) for k in range(0, len(poly) - 1, 2)]
        if len(pts) >= 3:
            pen.polygon(pts, fill=1)
    return np.asarray(canvas, dtype=bool)
