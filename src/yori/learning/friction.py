"""Friction estimation for grasping (seed chapter 4): a surface patch's RGB-D -> its mu.

The seed trains U-Net / TransUNet regressors on SMDRA images (loss 0.2 MSE + 0.8 MAE, Adam,
brightness and rotation augmentation) and feeds the estimate to the friction-aware grip law
(4.4.1, :func:`yori.skills.builtin.grasp.friction_aware_force`). What a grasp needs is the
coefficient of the one surface it closes on, so YORI's model regresses a patch of that surface
(:mod:`yori.learning.smdra` cuts them) with a small convolutional network -- three conv blocks,
global average pooling, a two-layer head, the output squashed into (0, ``MU_MAX``) -- trained
with the seed's loss and augmentation (quarter turns, flips, brightness x 0.8-1.2). It is
seeded (the same weights every run, on CPU) and trains in seconds on two cores.

Scored the way the dataset's README asks: the mean over materials of each material's mean
absolute error (``FrictionModel.evaluate``), against the baseline of one coefficient for every
surface (the training mean), and by what a grasp cares about -- whether the grip that the
estimate asks for (safety factor 3) still holds the surface's true friction.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.learning.smdra import SurfacePatches

__all__ = ["FrictionModel", "FrictionScore", "TrainConfig", "train_friction"]

MU_MAX = 1.5
"""Largest coefficient the model can answer (SMDRA's rig measures up to about 1.3)."""


@dataclass(frozen=True)
class TrainConfig:
    """Training settings (defaults: what the tests and the benchmark use)."""

    steps: int = 600
    batch: int = 32
    learning_rate: float = 3e-3
    """Adam's step (the seed's 1e-4 is for its much larger U-Net over 30-100 epochs)."""
    seed: int = 0
    threads: int = 2
    """torch intra-op threads (the development machine has two cores)."""


@dataclass(frozen=True)
class FrictionScore:
    """Per-material mean absolute error of the model and of the constant baseline."""

    per_material: dict[str, tuple[float, float, int]] = field(default_factory=dict)
    """material -> (model MAE, baseline MAE, patches)."""
    holds: float = 0.0
    """Fraction of patches whose true friction holds the grip the estimate asks for (safety
    factor 3: the estimate may be at most 3x the truth)."""
    baseline_holds: float = 0.0

    @property
    def mae(self) -> float:
        return float(np.mean([m for m, _, _ in self.per_material.values()]))

    @property
    def baseline_mae(self) -> float:
        return float(np.mean([b for _, b, _ in self.per_material.values()]))


class FrictionModel:
    """A trained patch -> mu regressor (:func:`train_friction`, or :meth:`load`)."""

    def __init__(self, net: Any, baseline: float) -> None:
        self.net = net
        self.baseline = baseline
        """The training set's mean coefficient (the constant it is compared with)."""

    def estimate(self, images: NDArray[np.float32]) -> NDArray[np.float64]:
        """mu of each (4, S, S) RGB-D patch of ``images`` (N, 4, S, S), or of one patch."""
        torch = require("torch")
        x = np.asarray(images, dtype=np.float32)
        single = x.ndim == 3
        batch = torch.from_numpy(x[None] if single else x)
        self.net.eval()
        with torch.no_grad():
            mu = _squash(torch, self.net(batch)).numpy().astype(np.float64)
        return mu[0:1].reshape(()) if single else mu

    def evaluate(self, patches: SurfacePatches, safety_factor: float = 3.0) -> FrictionScore:
        est = self.estimate(patches.images)
        per: dict[str, tuple[float, float, int]] = {}
        for name in sorted(set(patches.material.tolist())):
            m = patches.material == name
            truth = patches.friction[m]
            per[name] = (
                float(np.abs(est[m] - truth).mean()),
                float(np.abs(self.baseline - truth).mean()),
                int(m.sum()),
            )
        return FrictionScore(
            per,
            float(np.mean(est <= safety_factor * patches.friction)),
            float(np.mean(self.baseline <= safety_factor * patches.friction)),
        )

    def save(self, path: str | Path) -> None:
        torch = require("torch")
        torch.save({"state": self.net.state_dict(), "baseline": self.baseline}, Path(path))

    @classmethod
    def load(cls, path: str | Path) -> FrictionModel:
        torch = require("torch")
        blob = torch.load(Path(path), map_location="cpu", weights_only=True)
        net = _network(torch)
        net.load_state_dict(blob["state"])
        return cls(net, float(blob["baseline"]))


def train_friction(
    train: SurfacePatches, config: TrainConfig | None = None
) -> tuple[FrictionModel, list[float]]:
    """Fit the patch regressor to ``train``; returns it and the loss of every step."""
    torch = require("torch")
    cfg = config or TrainConfig()
    threads = torch.get_num_threads()
    torch.set_num_threads(cfg.threads)
    try:
        torch.manual_seed(cfg.seed)
        gen = torch.Generator().manual_seed(cfg.seed)
        net = _network(torch)
        opt = torch.optim.Adam(net.parameters(), lr=cfg.learning_rate)
        images = torch.from_numpy(np.ascontiguousarray(train.images))
        target = torch.from_numpy(train.friction.astype(np.float32))
        losses: list[float] = []
        net.train()
        for _ in range(cfg.steps):
            pick = torch.randint(len(train), (cfg.batch,), generator=gen)
            x = _augment(torch, images[pick], gen)
            err = _squash(torch, net(x)) - target[pick]
            loss = 0.2 * (err**2).mean() + 0.8 * err.abs().mean()  # the seed's loss
            opt.zero_grad()
            loss.backward()
            opt.step()
            losses.append(float(loss.detach()))
    finally:
        torch.set_num_threads(threads)
    return FrictionModel(net, float(train.friction.mean())), losses


def _augment(torch: Any, x: Any, gen: Any) -> Any:
    """A random quarter turn and flip of the batch, each patch's colours scaled by 0.8-1.2."""
    turns = int(torch.randint(4, (1,), generator=gen))
    x = torch.rot90(x, turns, (2, 3))
    if bool(torch.randint(2, (1,), generator=gen)):
        x = torch.flip(x, (3,))
    x = x.clone()
    x[:, :3] *= 0.8 + 0.4 * torch.rand(len(x), 1, 1, 1, generator=gen)
    return x


def _squash(torch: Any, raw: Any) -> Any:
    return MU_MAX * torch.sigmoid(raw[:, 0])


def _network(torch: Any) -> Any:
    nn = torch.nn

    def block(c_in: int, c_out: int) -> list[Any]:
        return [nn.Conv2d(c_in, c_out, 3, padding=1), nn.BatchNorm2d(c_out), nn.ReLU()]

    return nn.Sequential(
        *block(4, 16),
        nn.MaxPool2d(2),
        *block(16, 32),
        nn.MaxPool2d(2),
        *block(32, 64),
        nn.AdaptiveAvgPool2d(1),
        nn.Flatten(),
        nn.Linear(64, 32),
        nn.ReLU(),
        nn.Linear(32, 1),
    )
