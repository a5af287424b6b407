"""The Surface Material Dataset for Robotics Applications (SMDRA, seed chapter 4) as patches.

SMDRA (Noh et al., ICPR 2020) holds RGB-D scenes of material samples on a tile background,
with a polygon per sample and the friction coefficient the authors' rig measured for it. The
friction regression here learns a surface patch's coefficient from its look, so a scene is cut
into one square RGB-D patch per annotated sample: the centre half of the polygon's bounding box
(inside the sample), resampled to ``size`` x ``size``, RGB in [0, 1] and depth standardised per
scene (mean 0, std 1 over the valid, non-zero pixels).

The dataset's quirks, as read from its annotation file (``RGBDF.json``, COCO-Annotator export):
each scene appears twice (``image_IR_*`` -- in fact RGB -- and ``image_DEPTH_*``) with the same
polygons; an annotation's ``friction_coeff`` maps *every* measured material of its scene to its
coefficient, so the annotation's own one is the entry of its ``category_id``; plastic (``p``)
was never measured and has no entry (those annotations are skipped).

Nothing is downloaded: ``load_patches(path)`` reads a local copy whose folder is given by the
caller (the CLI's ``--data``) or the ``YORI_SMDRA`` environment variable. SMDRA is public (MIT
licence) at https://github.com/donghunnoh/SMDRA; any copy holding ``RGBDF.json`` beside the
``image_IR_*`` / ``image_DEPTH_*`` PNGs works.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InvalidInputError

__all__ = [
    "MATERIALS",
    "PATCH_SIZE",
    "SurfacePatches",
    "available",
    "cut_patch",
    "dataset_path",
    "default_path",
    "load_patches",
    "read_scene",
    "split_scenes",
]

PATCH_SIZE = 32
"""Side (pixels) of the patches the friction model is trained on."""
MATERIALS: dict[str, str] = {
    "cp": "carpet",
    "g": "grass",
    "w": "wood",
    "p": "plastic",
    "c": "concrete",
    "s": "sand",
    "r": "rubber",
    "ss": "stainless steel",
    "cb": "cardboard",
}
"""SMDRA category codes -> material names."""


@dataclass(frozen=True)
class SurfacePatches:
    """RGB-D patches of material samples with their measured friction coefficients.

    ``images``: (N, 4, S, S) float32, channels R, G, B, depth; ``friction``: (N,) measured mu;
    ``material``: (N,) material names; ``scene``: (N,) the scene each patch was cut from (a
    split by scene keeps a sample's two views and its neighbours out of the test set)."""

    images: NDArray[np.float32]
    friction: NDArray[np.float64]
    material: NDArray[np.str_]
    scene: NDArray[np.str_]

    def __len__(self) -> int:
        return len(self.friction)

    def subset(self, index: NDArray[np.intp]) -> SurfacePatches:
        return SurfacePatches(
            self.images[index], self.friction[index], self.material[index], self.scene[index]
        )

    def split(
        self, seed: int = 0, fractions: tuple[float, float] = (0.8, 0.1)
    ) -> tuple[SurfacePatches, SurfacePatches, SurfacePatches]:
        """Train / validation / test by scene (seed 4.4: 8:1:1), shuffled with ``seed``."""
        parts = split_scenes(self.scene.tolist(), seed, fractions)
        return tuple(  # type: ignore[return-value]
            self.subset(np.flatnonzero(np.isin(self.scene, part))) for part in parts
        )


def split_scenes(
    names: list[str], seed: int = 0, fractions: tuple[float, float] = (0.8, 0.1)
) -> tuple[NDArray[np.str_], NDArray[np.str_], NDArray[np.str_]]:
    """The distinct scene names of ``names`` shuffled with ``seed`` and cut 8:1:1 (seed 4.4)."""
    scenes = np.array(sorted(set(names)))
    np.random.default_rng(seed).shuffle(scenes)
    n_train = round(fractions[0] * len(scenes))
    n_val = round(fractions[1] * len(scenes))
    return scenes[:n_train], scenes[n_train : n_train + n_val], scenes[n_train + n_val :]


def default_path() -> Path | None:
    """The dataset folder named by ``$YORI_SMDRA``, or None when the variable is unset."""
    env = os.environ.get("YORI_SMDRA")
    return Path(env) if env else None


def dataset_path(path: str | Path | None = None) -> Path:
    """The SMDRA folder to read: ``path`` if given, else ``$YORI_SMDRA``; an
    :class:`InvalidInputError` naming both when neither is set or the folder has no index."""
    root = Path(path) if path is not None else default_path()
    if root is None:
        raise InvalidInputError(
            "no SMDRA dataset given: pass --data DIR or set YORI_SMDRA to the folder holding "
            "RGBDF.json and the image_IR_*/image_DEPTH_* PNGs (SMDRA, MIT licence: "
            "https://github.com/donghunnoh/SMDRA)"
        )
    if not (root / "RGBDF.json").is_file():
        raise InvalidInputError(
            f"no SMDRA dataset at {root}: RGBDF.json is missing (pass --data DIR or set "
            "YORI_SMDRA to the folder holding RGBDF.json and the image_IR_*/image_DEPTH_* PNGs)"
        )
    return root


def available() -> Path | None:
    """The dataset folder if ``$YORI_SMDRA`` names a readable copy, else None (for tests)."""
    root = default_path()
    return root if root is not None and (root / "RGBDF.json").is_file() else None


def load_patches(path: str | Path | None = None, size: int = PATCH_SIZE) -> SurfacePatches:
    """Every measured sample of the SMDRA copy at ``path`` (default :func:`default_path`) as a
    ``size`` x ``size`` RGB-D patch (see the module docstring)."""
    root = dataset_path(path)
    index = root / "RGBDF.json"
    data = json.loads(index.read_text())
    names = {im["id"]: im["file_name"] for im in data["images"]}
    codes = {c["id"]: c["name"] for c in data["categories"]}
    scenes: dict[str, NDArray[np.float32]] = {}
    images, friction, material, scene = [], [], [], []
    for ann in data["annotations"]:
        name = names[ann["image_id"]]
        mu = ann["friction_coeff"].get(str(ann["category_id"]))
        if not name.startswith("image_IR_") or mu is None:
            continue  # the DEPTH entry repeats the polygons; plastic was never measured
        if name not in scenes:
            scenes[name] = read_scene(root / name, root / name.replace("_IR_", "_DEPTH_"))
        images.append(cut_patch(scenes[name], _inside(ann["bbox"], scenes[name]), size))
        friction.append(float(mu))
        material.append(MATERIALS.get(codes[ann["category_id"]], codes[ann["category_id"]]))
        scene.append(name.removeprefix("image_IR_").removesuffix(".png"))
    if not images:
        raise InvalidInputError(f"the SMDRA index {index} lists no measured sample")
    return SurfacePatches(
        np.stack(images).astype(np.float32),
        np.asarray(friction, dtype=np.float64),
        np.asarray(material),
        np.asarray(scene),
    )


def _inside(box: list[float], scene: NDArray[np.float32]) -> tuple[float, float, float, float]:
    """An annotation's box clipped to its image (scaled polygons overhang by a fraction)."""
    rows, cols = scene.shape[:2]
    x0, y0 = min(max(box[0], 0.0), cols - 1.0), min(max(box[1], 0.0), rows - 1.0)
    x1, y1 = min(box[0] + box[2], float(cols)), min(box[1] + box[3], float(rows))
    return x0, y0, max(x1 - x0, 1.0), max(y1 - y0, 1.0)


def read_scene(rgb: str | Path, depth: str | Path) -> NDArray[np.float32]:
    """(H, W, 4) array of a colour image (RGB in [0, 1]) and its registered depth image
    (standardised over its valid, non-zero pixels)."""
    image_mod = require("PIL.Image")
    try:
        colour = np.asarray(image_mod.open(rgb).convert("RGB"), dtype=np.float32) / 255.0
        far = np.asarray(image_mod.open(depth), dtype=np.float32)
    except OSError as exc:
        raise InvalidInputError(f"cannot read the image: {exc}") from None
    if far.ndim != 2 or far.shape != colour.shape[:2]:
        raise InvalidInputError(
            f"{depth}: a depth image must be one channel of the colour image's size "
            f"{colour.shape[1]} x {colour.shape[0]}, got shape {far.shape}"
        )
    valid = far > 0
    if valid.any():
        v = far[valid]
        far = np.where(valid, (far - v.mean()) / (v.std() + 1e-6), 0.0).astype(np.float32)
    return np.concatenate([colour, far[..., None]], axis=2)


def cut_patch(
    scene: NDArray[np.float32], box: tuple[float, float, float, float] | list[float], size: int
) -> NDArray[np.float32]:
    """The centre half of the surface's ``box`` (x, y, width, height in pixels) of a
    :func:`read_scene` array, each channel resampled to ``size`` x ``size``: (4, size, size)."""
    image_mod = require("PIL.Image")
    x, y, w, h = box
    rows, cols = scene.shape[:2]
    if w <= 0 or h <= 0 or x < 0 or y < 0 or x + w > cols or y + h > rows:
        raise InvalidInputError(
            f"box {x:g},{y:g},{w:g},{h:g} is not inside the {cols} x {rows} image "
            "(x, y: its top-left corner; w, h > 0)"
        )
    side = max(8.0, min(w, h) / 2.0)
    cx, cy = x + w / 2.0, y + h / 2.0
    x0, y0 = int(max(0.0, cx - side / 2)), int(max(0.0, cy - side / 2))
    x1, y1 = int(min(cols, cx + side / 2)), int(min(rows, cy + side / 2))
    crop = scene[y0:y1, x0:x1]
    bilinear = image_mod.Resampling.BILINEAR
    return np.stack(
        [
            np.asarray(image_mod.fromarray(crop[..., k]).resize((size, size), bilinear))
            for k in range(4)
        ]
    )
