"""Training and scoring of the seed's dense friction models (seed 4.2-4.3) on SMDRA scenes.

:func:`train_dense` fits a :mod:`yori.learning.nets` U-Net or TransUNet to a
:class:`~yori.learning.smdra_scenes.SceneSet` with the seed's loss -- 0.2 MSE + 0.8 MAE over the
pixels of measured samples -- plus a cross-entropy term on the class head (the seed trains its
segmentation check as a separate network; here one network carries both heads), Adam, and the
seed's augmentation (rotation: quarter turns and flips; brightness x 0.8-1.2). Seeded, CPU.

:class:`DenseModel` answers a friction map for an image and the coefficient of one region of it
(a low quantile of the map over the region's pixels: the grasp's estimate), and scores itself on
held-out scenes the way the dataset README asks (per material, the mean absolute error over that
material's pixels; the score is the mean over materials) and by the class head's mean IU.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InvalidInputError
from yori.learning.smdra_scenes import CLASS_NAMES, SceneSet

__all__ = ["DenseConfig", "DenseModel", "DenseScore", "train_dense"]


@dataclass(frozen=True)
class DenseConfig:
    """Training settings; ``epochs`` passes over the training scenes in batches of ``batch``."""

    arch: str = "unet"
    width: int = 16
    """Channels of the first level (the paper's U-Net: 64)."""
    epochs: int = 30
    batch: int = 8
    learning_rate: float = 1e-3
    seg_weight: float = 0.5
    """Weight of the class head's cross-entropy beside the friction loss."""
    seed: int = 0
    threads: int = 1


@dataclass(frozen=True)
class DenseScore:
    per_material: dict[str, tuple[float, int]] = field(default_factory=dict)
    """material -> (MAE over its held-out pixels, pixels)."""
    mean_iu: float = 0.0
    pixel_accuracy: float = 0.0

    @property
    def mae(self) -> float:
        return float(np.mean([m for m, _ in self.per_material.values()]))


class DenseModel:
    """A trained dense network with the settings that rebuild it."""

    def __init__(self, net: Any, arch: str, sizes: dict[str, int], baseline: float) -> None:
        self.net, self.arch, self.sizes, self.baseline = net, arch, dict(sizes), baseline

    @property
    def size(self) -> int:
        return int(self.sizes["size"])

    def predict(self, images: NDArray[np.float32]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
        """Friction map (N, S, S) and class map (N, S, S) of (N, 4, S, S) inputs."""
        torch = require("torch")
        x = np.asarray(images, dtype=np.float32)
        if x.ndim != 4 or x.shape[1:] != (4, self.size, self.size):
            raise InvalidInputError(
                f"the {self.arch} model takes (N, 4, {self.size}, {self.size}) RGB-D inputs, "
                f"got shape {x.shape}"
            )
        self.net.eval()
        out_mu, out_cls = [], []
        with torch.no_grad():
            for k in range(0, len(x), 16):
                mu, logits = self.net(torch.from_numpy(x[k : k + 16]))
                out_mu.append(mu.numpy().astype(np.float64))
                out_cls.append(logits.argmax(1).numpy())
        return np.concatenate(out_mu), np.concatenate(out_cls)

    def region_friction(
        self, image: NDArray[np.float32], mask: NDArray[np.bool_], quantile: float = 0.1
    ) -> float:
        """The ``quantile`` of the friction map of one (4, S, S) image over ``mask``'s pixels
        (a low quantile: the grip is sized for the slipperiest part of the surface)."""
        if mask.shape != (self.size, self.size) or not mask.any():
            raise InvalidInputError(
                f"the region mask must be {self.size} x {self.size} with at least one pixel set"
            )
        mu, _ = self.predict(image[None])
        return float(np.quantile(mu[0][mask], quantile))

    def evaluate(self, scenes: SceneSet) -> DenseScore:
        mu, cls = self.predict(scenes.images)
        return score_maps(mu, cls, scenes)

    def save(self, path: str | Path) -> None:
        torch = require("torch")
        blob = {
            "arch": self.arch,
            "sizes": self.sizes,
            "baseline": self.baseline,
            "state": self.net.state_dict(),
        }
        torch.save(blob, Path(path))

    @classmethod
    def load(cls, path: str | Path) -> DenseModel:
        torch = require("torch")
        from yori.learning import nets

        blob = torch.load(Path(path), map_location="cpu", weights_only=True)
        net = nets.build(blob["arch"], **_net_kwargs(blob["arch"], blob["sizes"]))
        net.load_state_dict(blob["state"])
        return cls(net, blob["arch"], blob["sizes"], float(blob["baseline"]))


def score_maps(
    mu: NDArray[np.float64], cls: NDArray[np.intp] | None, scenes: SceneSet
) -> DenseScore:
    """Per-material friction MAE over measured pixels, and (with ``cls``) mean IU / accuracy."""
    per: dict[str, tuple[float, int]] = {}
    for region in scenes.regions:
        if region.friction is None:
            continue
        m = region.mask & scenes.measured[region.scene]
        err = np.abs(mu[region.scene][m] - scenes.friction[region.scene][m])
        tot, n = per.get(region.material, (0.0, 0))
        per[region.material] = (tot + float(err.sum()), n + int(m.sum()))
    per = {k: (tot / n, n) for k, (tot, n) in sorted(per.items()) if n}
    if cls is None:
        return DenseScore(per)
    ious = []
    for c in range(len(CLASS_NAMES)):
        truth, guess = scenes.classes == c, cls == c
        union = (truth | guess).sum()
        if truth.any():
            ious.append((truth & guess).sum() / union)
    return DenseScore(per, float(np.mean(ious)), float((cls == scenes.classes).mean()))


def _net_kwargs(arch: str, sizes: dict[str, int]) -> dict[str, int]:
    keep = ("width", "classes") if arch == "unet" else ("width", "classes", "size")
    return {k: int(sizes[k]) for k in keep}


def train_dense(
    train: SceneSet, config: DenseConfig | None = None
) -> tuple[DenseModel, list[float]]:
    """Fit the dense network of ``config.arch`` to ``train``; returns it and each step's loss."""
    torch = require("torch")
    from yori.learning import nets

    cfg = config or DenseConfig()
    size = int(train.images.shape[-1])
    sizes = {"width": cfg.width, "classes": len(CLASS_NAMES), "size": size}
    threads = torch.get_num_threads()
    torch.set_num_threads(cfg.threads)
    try:
        torch.manual_seed(cfg.seed)
        gen = torch.Generator().manual_seed(cfg.seed)
        net = nets.build(cfg.arch, **_net_kwargs(cfg.arch, sizes))
        opt = torch.optim.Adam(net.parameters(), lr=cfg.learning_rate)
        data = [
            torch.from_numpy(np.ascontiguousarray(a))
            for a in (train.images, train.friction, train.measured, train.classes)
        ]
        losses: list[float] = []
        net.train()
        for _ in range(cfg.epochs):
            order = torch.randperm(len(train), generator=gen)
            for k in range(0, len(train), cfg.batch):
                pick = order[k : k + cfg.batch]
                x, mu, ok, cls = _augment(torch, [d[pick] for d in data], gen)
                loss = _loss(torch, net(x), mu, ok, cls, cfg.seg_weight)
                opt.zero_grad()
                loss.backward()
                opt.step()
                losses.append(float(loss.detach()))
    finally:
        torch.set_num_threads(threads)
    baseline = float(train.friction[train.measured].mean())
    return DenseModel(net, cfg.arch, sizes, baseline), losses


def _loss(torch: Any, out: Any, mu: Any, ok: Any, cls: Any, seg_weight: float) -> Any:
    pred, logits = out
    err = (pred - mu)[ok]
    reg = 0.2 * (err**2).mean() + 0.8 * err.abs().mean() if err.numel() else pred.sum() * 0
    return reg + seg_weight * torch.nn.functional.cross_entropy(logits, cls)


def _augment(torch: Any, batch: list[Any], gen: Any) -> list[Any]:
    """One random quarter turn and flip for the batch (images and labels alike), each image's
    colours scaled by 0.8-1.2 (the seed's rotation and brightness augmentation)."""
    turns = int(torch.randint(4, (1,), generator=gen))
    flip = bool(torch.randint(2, (1,), generator=gen))
    out = []
    for t in batch:
        dims = (t.ndim - 2, t.ndim - 1)
        t = torch.rot90(t, turns, dims)
        out.append(torch.flip(t, (t.ndim - 1,)) if flip else t)
    x = out[0].clone()
    x[:, :3] *= 0.8 + 0.4 * torch.rand(len(x), 1, 1, 1, generator=gen)
    out[0] = x
    return out
