"""Diffusion Policy (Chi et al., 2023; seed 5.3.2): a 1-D conditional U-Net over action chunks.

The network ``eps_theta(o, a^k, k)`` predicts the noise in a chunk of :data:`HORIZON` future
actions, conditioned (FiLM: a per-channel scale and bias in every residual block) on the last
:data:`OBS_STEPS` observations and the diffusion step. Training is DDPM's (eq. 5.3): a random
step ``k`` of a squared-cosine schedule with :data:`TRAIN_STEPS` steps, noise the chunk, regress
the noise. Sampling is DDIM (deterministic, :data:`SAMPLE_STEPS` of the schedule's steps). At
run time the policy executes :data:`EXEC_STEPS` actions of each chunk, then replans (T_a of the
seed's implementation notes).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from yori._optional import require
from yori.learning.receive.episodes import ACT_DIM, OBS_DIM, Episodes

__all__ = [
    "EXEC_STEPS",
    "HORIZON",
    "OBS_STEPS",
    "build_diffusion",
    "diffusion_loss",
    "diffusion_windows",
    "sample_chunk",
    "schedule",
]

HORIZON = 16
OBS_STEPS = 2
EXEC_STEPS = 8
TRAIN_STEPS = 50
SAMPLE_STEPS = 8


def schedule(steps: int = TRAIN_STEPS) -> Any:
    """Cumulative signal fractions alpha_bar_k of the squared-cosine schedule, k = 0..steps-1."""
    torch = require("torch")
    s = 0.008
    t = torch.arange(steps + 1, dtype=torch.float32) / steps
    f = torch.cos((t + s) / (1 + s) * math.pi / 2) ** 2
    ab = f[1:] / f[0]
    return ab.clamp(1e-4, 0.9999)


def build_diffusion(channels: tuple[int, int] = (16, 32), cond: int = 32) -> Any:
    """The conditional U-Net (module docstring)."""
    torch = require("torch")
    nn = torch.nn

    class Block(nn.Module):  # type: ignore[misc,name-defined]
        def __init__(self, cin: int, cout: int) -> None:
            super().__init__()
            self.c1 = nn.Sequential(
                nn.Conv1d(cin, cout, 5, padding=2), nn.GroupNorm(8, cout), nn.Mish()
            )
            self.c2 = nn.Sequential(
                nn.Conv1d(cout, cout, 5, padding=2), nn.GroupNorm(8, cout), nn.Mish()
            )
            self.film = nn.Linear(cond, 2 * cout)
            self.skip = nn.Conv1d(cin, cout, 1) if cin != cout else nn.Identity()

        def forward(self, x: Any, c: Any) -> Any:
            h = self.c1(x)
            scale, bias = self.film(c).unsqueeze(-1).chunk(2, dim=1)
            h = self.c2(h * (1 + scale) + bias)
            return h + self.skip(x)

    class UNet(nn.Module):  # type: ignore[misc,name-defined]
        def __init__(self) -> None:
            super().__init__()
            c1, c2 = channels
            self.cond = nn.Sequential(
                nn.Linear(OBS_STEPS * OBS_DIM + 32, cond), nn.Mish(), nn.Linear(cond, cond)
            )
            self.down1, self.down2 = Block(ACT_DIM, c1), Block(c1, c2)
            self.pool = nn.Conv1d(c2, c2, 3, stride=2, padding=1)
            self.mid = Block(c2, c2)
            self.up = nn.ConvTranspose1d(c2, c2, 4, stride=2, padding=1)
            self.up2, self.up1 = Block(2 * c2, c1), Block(2 * c1, c1)
            self.out = nn.Conv1d(c1, ACT_DIM, 1)

        def forward(self, x: Any, k: Any, obs: Any) -> Any:
            half = 16
            freqs = torch.exp(-math.log(1000.0) * torch.arange(half, dtype=torch.float32) / half)
            ang = k.float().unsqueeze(-1) * freqs
            c = self.cond(torch.cat([obs.flatten(1), ang.sin(), ang.cos()], dim=-1))
            h = x.transpose(1, 2)  # (B, ACT, H)
            h1 = self.down1(h, c)
            h2 = self.down2(h1, c)
            m = self.up(self.mid(self.pool(h2), c))
            u2 = self.up2(torch.cat([m, h2], 1), c)
            u1 = self.up1(torch.cat([u2, h1], 1), c)
            return self.out(u1).transpose(1, 2)

    return UNet()


def diffusion_windows(ep: Episodes) -> tuple[np.ndarray, np.ndarray]:
    """(obs windows (N, OBS_STEPS, OBS_DIM), action chunks (N, HORIZON, ACT_DIM)), normalised;
    the first observation is repeated before the start, the last action held after the end."""
    obs_w, act_w = [], []
    n = ep.norm
    for e in range(ep.obs.shape[0]):
        T = int(ep.mask[e].sum())
        o, a = n.obs(ep.obs[e, :T]), n.act(ep.act[e, :T])
        a_pad = np.vstack([a, np.repeat(n.act(np.zeros((1, ACT_DIM))), HORIZON, 0)])
        for t in range(T):
            idx = np.clip(np.arange(t - OBS_STEPS + 1, t + 1), 0, None)
            obs_w.append(o[idx])
            act_w.append(a_pad[t : t + HORIZON])
    return np.asarray(obs_w, dtype=np.float32), np.asarray(act_w, dtype=np.float32)


def diffusion_loss(model: Any, obs: Any, act: Any, gen: Any) -> Any:
    """DDPM noise-regression loss of a batch (eq. 5.3)."""
    torch = require("torch")
    ab = schedule()
    k = torch.randint(0, TRAIN_STEPS, (act.shape[0],), generator=gen)
    eps = torch.randn(act.shape, generator=gen)
    a = ab[k].sqrt().view(-1, 1, 1) * act + (1 - ab[k]).sqrt().view(-1, 1, 1) * eps
    return torch.nn.functional.mse_loss(model(a, k, obs), eps)


def sample_chunk(model: Any, obs: Any, gen: Any, steps: int = SAMPLE_STEPS) -> Any:
    """DDIM sampling (eta = 0) of one action chunk per observation window, normalised units."""
    torch = require("torch")
    ab = schedule()
    ks = torch.linspace(TRAIN_STEPS - 1, 0, steps).round().long()
    x = torch.randn((obs.shape[0], HORIZON, ACT_DIM), generator=gen)
    with torch.no_grad():
        for i, k in enumerate(ks):
            eps = model(x, k.repeat(obs.shape[0]), obs)
            a_k = ab[k]
            x0 = ((x - (1 - a_k).sqrt() * eps) / a_k.sqrt()).clamp(-6.0, 6.0)
            a_prev = ab[ks[i + 1]] if i + 1 < len(ks) else torch.tensor(1.0)
            x = a_prev.sqrt() * x0 + (1 - a_prev).sqrt() * eps
    return x
