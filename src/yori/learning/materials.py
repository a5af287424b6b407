"""SMDRA materials as the simulation uses them: measured friction and a colour texture each.

``src/yori/data/friction/materials/`` ships, for each measured SMDRA material, a 64 x 64 RGB
texture cut from one of its samples (from a scene of the held-out split of seed 0, so the shipped
estimator never trained on it) and ``materials.json`` with the dataset's mean measured coefficient
of each material, plus a texture of the tile background. :func:`export_materials` rebuilds them
from a dataset copy (SMDRA: MIT licence, copyright 2023 donghunnoh).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InvalidInputError, UnknownNameError

__all__ = [
    "TEXTURE_SIZE",
    "Material",
    "export_materials",
    "material",
    "material_names",
    "texture_rgb",
]

TEXTURE_SIZE = 64


@dataclass(frozen=True)
class Material:
    name: str
    friction: float
    """SMDRA's mean measured coefficient of the material."""
    texture: Path


def _folder() -> Path:
    return Path(str(resources.files("yori") / "data" / "friction" / "materials"))


def material_names() -> tuple[str, ...]:
    index = json.loads((_folder() / "materials.json").read_text())
    return tuple(sorted(k for k in index["friction"]))


def material(name: str) -> Material:
    """The shipped SMDRA material ``name`` (e.g. ``wood``, ``stainless steel``), or ``tile``
    (the background: no measured friction, the SMDRA authors' 0.24)."""
    folder = _folder()
    index = json.loads((folder / "materials.json").read_text())
    key = name.replace("_", " ")
    if key == "tile":
        return Material("tile", float(index["tile_friction"]), folder / "tile.png")
    if key not in index["friction"]:
        raise UnknownNameError("SMDRA material", name, [*index["friction"], "tile"])
    return Material(key, float(index["friction"][key]), folder / f"{key.replace(' ', '_')}.png")


def export_materials(data: str | Path | None, out: str | Path, seed: int = 0) -> list[str]:
    """Write the textures and ``materials.json`` from the SMDRA copy at ``data`` into ``out``;
    returns the files written."""
    from yori.learning.smdra import read_scene
    from yori.learning.smdra_scenes import load_scenes

    image_mod = require("PIL.Image")
    scenes = load_scenes(data, size=TEXTURE_SIZE)
    _train, _val, test = scenes.split(seed)
    held_out = set(test.names.tolist())
    out_dir = Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    sums: dict[str, list[float]] = {}
    picked: dict[str, tuple[str, tuple[float, float, float, float]]] = {}
    for r in scenes.regions:
        if r.friction is None:
            continue
        sums.setdefault(r.material, []).append(r.friction)
        name = str(scenes.names[r.scene])
        best = picked.get(r.material)
        if best is None or (name in held_out and best[0] not in held_out):
            picked[r.material] = (name, r.box)
    written = []
    for mat, (name, box) in sorted(picked.items()):
        full = read_scene(
            scenes.root / f"image_IR_{name}.png", scenes.root / f"image_DEPTH_{name}.png"
        )
        crop = _centre(full[..., :3], box, 0.5)
        path = out_dir / f"{mat.replace(' ', '_')}.png"
        _save(image_mod, crop, path)
        written.append(path.name)
    tile = _background(scenes)
    _save(image_mod, tile, out_dir / "tile.png")
    index = {
        "source": "SMDRA (Noh et al., ICPR 2020), MIT licence, copyright 2023 donghunnoh",
        "friction": {m: round(float(np.mean(v)), 4) for m, v in sorted(sums.items())},
        "rgb": {m: texture_rgb(out_dir / f"{m.replace(' ', '_')}.png") for m in sorted(picked)},
        "tile_friction": 0.24,
        "textures_from": {m: f"image_IR_{n}.png" for m, (n, _b) in sorted(picked.items())},
    }
    (out_dir / "materials.json").write_text(json.dumps(index, indent=1) + "\n")
    return [*written, "tile.png", "materials.json"]


def texture_rgb(path: Path) -> list[float]:
    """Mean colour of a texture PNG, 0-1 (3 decimals): the material's colour in the kitchen."""
    image_mod = require("PIL.Image")
    with image_mod.open(path) as img:
        rgb = np.asarray(img.convert("RGB"), dtype=np.float64) / 255.0
    return [round(float(c), 3) for c in rgb.reshape(-1, 3).mean(axis=0)]


def _centre(
    rgb: NDArray[np.float32], box: tuple[float, float, float, float], share: float
) -> NDArray[np.float32]:
    x, y, w, h = box
    cx, cy, side = x + w / 2, y + h / 2, share * min(w, h)
    x0, y0 = int(max(0, cx - side / 2)), int(max(0, cy - side / 2))
    return rgb[y0 : y0 + int(side), x0 : x0 + int(side)]


def _background(scenes: object) -> NDArray[np.float32]:
    """A window of tile with no annotated pixel, from the first scene that has one."""
    from yori.learning.smdra import read_scene

    s = scenes
    for k, name in enumerate(s.names):  # type: ignore[attr-defined]
        free = s.classes[k] == 0  # type: ignore[attr-defined]
        side = TEXTURE_SIZE // 4
        for y in range(0, TEXTURE_SIZE - side, 2):
            for x in range(0, TEXTURE_SIZE - side, 2):
                if free[y : y + side, x : x + side].all():
                    full = read_scene(
                        s.root / f"image_IR_{name}.png",  # type: ignore[attr-defined]
                        s.root / f"image_DEPTH_{name}.png",  # type: ignore[attr-defined]
                    )
                    f = full.shape[0] / TEXTURE_SIZE
                    return full[
                        int(y * f) : int((y + side) * f), int(x * f) : int((x + side) * f), :3
                    ]
    raise InvalidInputError("no scene of the dataset shows a patch of bare tile")


def _save(image_mod: object, rgb: NDArray[np.float32], path: Path) -> None:
    pil = image_mod  # type: ignore[assignment]
    img = pil.fromarray((np.clip(rgb, 0, 1) * 255).astype(np.uint8))  # type: ignore[attr-defined]
    img.resize((TEXTURE_SIZE, TEXTURE_SIZE), pil.Resampling.BILINEAR).save(path)  # type: ignore[attr-defined]
