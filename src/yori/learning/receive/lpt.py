"""Latent Plan Transformer (Kong et al., 2024; seed 5.3.3): a latent plan z behind a trajectory.

``p(tau, y) = int p_alpha(z) p_beta(tau | z) p_gamma(y | z) dz`` with

* the prior ``z = U_alpha(z0)``, ``z0 ~ N(0, I)`` (an MLP, :data:`LATENT` dimensions);
* the policy generator ``p_beta(a_t | o_<=t, a_<t, z)``: a causal transformer over per-step
  observation tokens after a plan token made from z; Gaussian actions with a fixed spread
  (``sigma``), i.e. a mean-squared error. The previous actions enter through the observed
  joint velocities (``a_{t-1} = dq_t dt``) rather than as tokens of their own: fed the
  demonstrated actions, the network learned to copy the last one (teacher-forced error 0.015,
  normalised) and drifted 17 cm off the box in closed loop. Training adds Gaussian noise
  (:data:`OBS_NOISE`, normalised units) to the observations, so the generator learns to come
  back to the demonstrations from states near them;
* the return head ``p_gamma(y | z)``: an MLP, Gaussian.

Training is maximum likelihood with posterior inference by short-run Langevin dynamics in
z0-space, ``z0 <- z0 + s^2/2 grad log p(z0 | tau, y) + s eps``, with one persistent chain per
training episode (each visit continues from the last sample), then a gradient step on
alpha, beta, gamma at the sampled z0. Generation: ``z0`` from Langevin on ``p(z0 | y*)`` for a
wanted return ``y*``, then actions autoregressively; replanning (seed 5.3.3) re-samples ``z0 ~
p(z0 | tau_<=t, y*)`` from the previous z0 with a few Langevin steps, then emits the next action.
The context is the last :data:`CONTEXT` steps (a sliding window for long rollouts).
"""

from __future__ import annotations

from typing import Any

from yori._optional import require
from yori.learning.receive.episodes import ACT_DIM, OBS_DIM

__all__ = ["CONTEXT", "LATENT", "build_lpt", "langevin", "lpt_energy"]

LATENT = 16
CONTEXT = 96
SIGMA_A = 0.3
"""Spread of an action (normalised units) in the generator's likelihood."""
OBS_NOISE = 0.1
"""Spread of the noise added to the (normalised) observations in training."""
SIGMA_Y = 0.3
"""Spread of the return (normalised units) in the return head's likelihood."""


def build_lpt(width: int = 48, layers: int = 2, heads: int = 4) -> Any:
    """The three networks of the module docstring, in one module."""
    torch = require("torch")
    nn = torch.nn

    class LPT(nn.Module):  # type: ignore[misc,name-defined]
        def __init__(self) -> None:
            super().__init__()
            self.prior = nn.Sequential(nn.Linear(LATENT, 64), nn.GELU(), nn.Linear(64, LATENT))
            self.plan = nn.Linear(LATENT, width)
            self.obs = nn.Linear(OBS_DIM, width)
            self.pos = nn.Parameter(torch.zeros(CONTEXT + 1, width))
            layer = nn.TransformerEncoderLayer(
                width, heads, 2 * width, dropout=0.0, batch_first=True, norm_first=True
            )
            self.body = nn.TransformerEncoder(layer, layers, enable_nested_tensor=False)
            self.head = nn.Sequential(nn.LayerNorm(width), nn.Linear(width, ACT_DIM))
            self.ret = nn.Sequential(nn.Linear(LATENT, 64), nn.GELU(), nn.Linear(64, 1))
            nn.init.normal_(self.pos, std=0.02)

        def z(self, z0: Any) -> Any:
            return z0 + self.prior(z0)

        def forward(self, z0: Any, obs: Any) -> Any:
            """Action means (B, T, 3) for observations (B, T, 10)."""
            T = obs.shape[1]
            tok = torch.cat([self.plan(self.z(z0)).unsqueeze(1), self.obs(obs)], 1)
            tok = tok + self.pos[: T + 1]
            causal = torch.triu(torch.full((T + 1, T + 1), float("-inf")), diagonal=1)
            return self.head(self.body(tok, mask=causal, is_causal=True))[:, 1:]

        def ret_of(self, z0: Any) -> Any:
            return self.ret(self.z(z0)).squeeze(-1)

    return LPT()


def lpt_energy(model: Any, z0: Any, obs: Any, act: Any, mask: Any, ret: Any | None) -> Any:
    """``-log p(z0, tau, y)`` per sequence (up to constants); ``ret=None`` leaves y out."""
    mean = model(z0, obs)
    nll = (((mean - act) ** 2).sum(-1) * mask).sum(-1) / (2 * SIGMA_A**2)
    e = nll + 0.5 * (z0**2).sum(-1)
    if ret is not None:
        e = e + (model.ret_of(z0) - ret) ** 2 / (2 * SIGMA_Y**2)
    return e


def langevin(
    model: Any,
    z0: Any,
    obs: Any,
    act: Any,
    mask: Any,
    ret: Any | None,
    steps: int,
    step_size: float,
    gen: Any,
    noise: bool = True,
) -> Any:
    """Short-run Langevin dynamics on ``p(z0 | tau, y)`` from ``z0`` (module docstring)."""
    torch = require("torch")
    z = z0.detach().clone()
    for _ in range(steps):
        z.requires_grad_(True)
        e = lpt_energy(model, z, obs, act, mask, ret).sum()
        (g,) = torch.autograd.grad(e, z)
        with torch.no_grad():
            z = z - 0.5 * step_size**2 * g
            if noise:
                z = z + step_size * torch.randn(z.shape, generator=gen)
    return z.detach()
