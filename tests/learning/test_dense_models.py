"""The seed's dense networks (U-Net, TransUNet): shapes, a few training steps, save / load.

No dataset needed: a tiny synthetic scene set whose left half is one "material" (mu 0.1) and
right half another (mu 0.4), told apart by colour.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from yori.learning.dense import DenseConfig, DenseModel, score_maps, train_dense  # noqa: E402
from yori.learning.smdra_scenes import Region, SceneSet  # noqa: E402


def _toy(n: int = 8, size: int = 16) -> SceneSet:
    rng = np.random.default_rng(0)
    images = rng.normal(0.5, 0.05, (n, 4, size, size)).astype(np.float32)
    left = np.zeros((size, size), bool)
    left[:, : size // 2] = True
    images[:, 0][:, left] += 0.4  # the left material is redder
    friction = np.where(left, 0.1, 0.4).astype(np.float32)[None].repeat(n, 0)
    classes = np.where(left, 1, 2)[None].repeat(n, 0).astype(np.int64)
    regions = tuple(
        Region(k, name, mu, (0.0, 0.0, 1.0, 1.0), mask)
        for k in range(n)
        for name, mu, mask in (("a", 0.1, left), ("b", 0.4, ~left))
    )
    return SceneSet(
        images,
        classes,
        friction,
        np.ones_like(left)[None].repeat(n, 0),
        np.array([f"{k}" for k in range(n)]),
        regions,
        Path("."),
    )


@pytest.mark.parametrize("arch", ["unet", "transunet"])
def test_forward_shapes_and_range(arch: str) -> None:
    from yori.learning import nets

    net = nets.build(arch, width=4, classes=10, **({"size": 32} if arch == "transunet" else {}))
    with torch.no_grad():
        mu, logits = net(torch.zeros(2, 4, 32, 32))
    assert tuple(mu.shape) == (2, 32, 32) and tuple(logits.shape) == (2, 10, 32, 32)
    assert float(mu.min()) > 0.0 and float(mu.max()) < nets.MU_MAX


def test_transunet_refuses_another_input_size() -> None:
    from yori.learning import nets

    net = nets.build("transunet", width=4, size=32)
    with pytest.raises(ValueError, match="built for 32 x 32 inputs got 64 x 64"):
        net(torch.zeros(1, 4, 64, 64))
    with pytest.raises(ValueError, match="valid: unet, transunet"):
        nets.build("fcn")


@pytest.mark.parametrize("arch", ["unet", "transunet"])
def test_a_tiny_model_learns_the_two_materials(arch: str, tmp_path: Path) -> None:
    toy = _toy()
    cfg = DenseConfig(arch=arch, width=4, epochs=40, batch=4, learning_rate=1e-2)
    model, losses = train_dense(toy, cfg)
    assert np.mean(losses[-5:]) < 0.5 * np.mean(losses[:5]), losses[:5] + losses[-5:]
    score = model.evaluate(toy)
    constant = score_maps(np.full(toy.friction.shape, model.baseline), None, toy)
    assert constant.mae == pytest.approx(0.15, abs=1e-6)
    assert score.mae < 0.5 * constant.mae, score.per_material
    model.save(tmp_path / "m.pt")
    again = DenseModel.load(tmp_path / "m.pt")
    np.testing.assert_allclose(again.predict(toy.images)[0], model.predict(toy.images)[0])
    right = ~toy.regions[0].mask
    assert again.region_friction(toy.images[0], right) > again.region_friction(
        toy.images[0], toy.regions[0].mask
    )
