"""The shipped friction estimator: hash-checked weights that answer without a dataset.

The images are the shipped SMDRA textures (samples of held-out scenes) laid on the tile
background, so the checks need no dataset and no training.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("torch")
Image = pytest.importorskip("PIL.Image")

from yori.cli import main  # noqa: E402
from yori.exceptions import EXIT_OK, YoriError  # noqa: E402
from yori.learning import shipped  # noqa: E402
from yori.learning.materials import material  # noqa: E402


def _scene(name: str, folder: Path) -> tuple[Path, Path]:
    """A 192 x 192 colour image: a 64 x 64 sample of ``name`` in the middle of tile; a flat
    depth image (1 m, the sample 1 cm nearer)."""
    tile = Image.open(material("tile").texture).convert("RGB")
    canvas = Image.new("RGB", (192, 192))
    for x in range(0, 192, 64):
        for y in range(0, 192, 64):
            canvas.paste(tile, (x, y))
    canvas.paste(Image.open(material(name).texture).convert("RGB"), (64, 64))
    depth = np.full((192, 192), 1000, np.uint16)
    depth[64:128, 64:128] = 990
    rgb, d = folder / f"{name}.png", folder / f"{name}_depth.png"
    canvas.save(rgb)
    Image.fromarray(depth).save(d)
    return rgb, d


def test_the_shipped_weights_load_and_are_hash_checked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    model = shipped.load_shipped()
    assert model.arch == "unet" and model.size == 64
    assert shipped.shipped_path().stat().st_size < 4_000_000  # a few MB at most
    bad = tmp_path / "unet.pt"
    shutil.copy(shipped.shipped_path(), bad)
    blob = bytearray(bad.read_bytes())
    blob[-100] ^= 0xFF
    bad.write_bytes(bytes(blob))
    monkeypatch.setattr(shipped, "shipped_path", lambda: bad)
    shipped.load_shipped.cache_clear()
    try:
        with pytest.raises(YoriError, match="fail their hash check"):
            shipped.load_shipped()
    finally:
        shipped.load_shipped.cache_clear()


def test_estimate_from_the_shipped_weights_tells_sand_from_cardboard(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    answers = {}
    for name in ("sand", "cardboard"):
        rgb, depth = _scene(name, tmp_path)
        capsys.readouterr()
        code = main(["friction", "estimate", str(rgb), str(depth), "--box", "64,64,64,64"])
        assert code == EXIT_OK
        answers[name] = float(capsys.readouterr().out.split(":")[1])
    # measured means: sand 0.057, cardboard 0.263
    assert answers["sand"] < 0.15 < 0.2 < answers["cardboard"] < 0.35, answers
