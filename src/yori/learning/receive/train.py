"""Training both policies on CPU (seeded): DDPM for the diffusion policy, Langevin-EM for LPT.

Both add Gaussian noise (``OBS_NOISE``, normalised units) to the observations they are
conditioned on, so that in closed loop, off the demonstrated states, they steer back.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from yori._optional import require
from yori.exceptions import InvalidInputError
from yori.learning.receive.diffusion import build_diffusion, diffusion_loss, diffusion_windows
from yori.learning.receive.episodes import Episodes
from yori.learning.receive.lpt import LATENT, OBS_NOISE, build_lpt, langevin, lpt_energy

__all__ = ["SHIPPED", "TrainConfig", "train_diffusion", "train_lpt"]

SHIPPED: dict[str, dict[str, float]] = {
    "diffusion": {"trials": 5, "steps": 1500, "obs_noise": 0.0},
    "lpt": {"trials": 10, "steps": 500, "obs_noise": OBS_NOISE},
}
"""What made the shipped weights (``yori-cli policy train``'s defaults): demonstrations per
condition of the seed-0 set, training steps, observation noise. The diffusion policy trained
on the 200-demonstration set with noise caught fewer held-out throws (13/20 against 17/20)."""


@dataclass(frozen=True)
class TrainConfig:
    """Training settings (:data:`SHIPPED` has what differs per policy for the shipped weights)."""

    steps: int = 2000
    batch: int = 64
    lr: float = 2e-3
    seed: int = 0
    langevin_steps: int = 4
    langevin_size: float = 0.05
    obs_noise: float = OBS_NOISE

    def __post_init__(self) -> None:
        if self.steps < 1 or self.batch < 1 or not self.lr > 0.0:
            raise InvalidInputError(
                f"training needs steps >= 1, batch >= 1 and lr > 0 (got {self.steps}, "
                f"{self.batch}, {self.lr})"
            )


def _optimiser(model: Any, cfg: TrainConfig) -> tuple[Any, Any]:
    torch = require("torch")
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=1e-5)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, cfg.steps, eta_min=cfg.lr * 0.05)
    return opt, sched


def train_diffusion(ep: Episodes, cfg: TrainConfig) -> tuple[Any, list[float]]:
    """DDPM training of the conditional U-Net; returns (model, per-step losses)."""
    torch = require("torch")
    torch.manual_seed(cfg.seed)
    gen = torch.Generator().manual_seed(cfg.seed)
    obs_np, act_np = diffusion_windows(ep)
    obs, act = torch.from_numpy(obs_np), torch.from_numpy(act_np)
    model = build_diffusion()
    opt, sched = _optimiser(model, cfg)
    losses = []
    for _ in range(cfg.steps):
        i = torch.randint(0, obs.shape[0], (min(cfg.batch, obs.shape[0]),), generator=gen)
        o = obs[i] + cfg.obs_noise * torch.randn(obs[i].shape, generator=gen)
        loss = diffusion_loss(model, o, act[i], gen)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        losses.append(float(loss.detach()))
    return model.eval(), losses


def train_lpt(ep: Episodes, cfg: TrainConfig) -> tuple[Any, list[float]]:
    """Maximum likelihood with persistent Langevin posteriors; (model, per-step losses)."""
    torch = require("torch")
    torch.manual_seed(cfg.seed)
    gen = torch.Generator().manual_seed(cfg.seed)
    n = ep.norm
    obs = torch.tensor(np.where(ep.mask[..., None], n.obs(ep.obs), 0.0), dtype=torch.float32)
    act = torch.tensor(np.where(ep.mask[..., None], n.act(ep.act), 0.0), dtype=torch.float32)
    mask = torch.tensor(ep.mask, dtype=torch.float32)
    ret = torch.tensor(n.ret(ep.ret), dtype=torch.float32)
    chains = torch.zeros((obs.shape[0], LATENT))
    model = build_lpt()
    opt, sched = _optimiser(model, cfg)
    batch = min(max(cfg.batch // 4, 1), obs.shape[0])
    losses = []
    for _ in range(cfg.steps):
        i = torch.randperm(obs.shape[0], generator=gen)[:batch]
        o = obs[i] + cfg.obs_noise * torch.randn(obs[i].shape, generator=gen) * mask[i, :, None]
        z = langevin(
            model,
            chains[i],
            o,
            act[i],
            mask[i],
            ret[i],
            cfg.langevin_steps,
            cfg.langevin_size,
            gen,
        )
        chains[i] = z
        e = lpt_energy(model, z, o, act[i], mask[i], ret[i]) - 0.5 * (z**2).sum(-1)
        loss = (e / mask[i].sum(-1).clamp(min=1.0)).mean()
        opt.zero_grad()
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        opt.step()
        sched.step()
        losses.append(float(loss.detach()))
    return model.eval(), losses
