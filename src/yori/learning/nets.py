"""The seed's dense friction networks (seed 4.2, Fig. 4.6-4.7) in plain PyTorch.

Imported lazily (it imports torch at the top): :mod:`yori.learning.dense` loads it on use.

Both take an RGB-D image (B, 4, S, S) and answer two per-pixel heads: the friction coefficient
(B, S, S), squashed into (0, ``MU_MAX``), and material-class logits (B, C, S, S) for the
segmentation check of seed Table 4.2. Activations are leaky ReLUs (the seed's LReLU, Table 4.1).

- :class:`UNet` (Ronneberger et al. 2015, Fig. 4.6): four encoder levels of two 3x3 conv +
  batch-norm + LReLU, max-pool between them, a mirrored decoder of transposed-conv upsampling and
  concatenated skip connections.
- :class:`TransUNet` (Chen et al. 2021, Fig. 4.7): a CNN encoder (three levels, in place of the
  paper's ResNet-50) whose 1/8-scale features are cut into 1x1 patches, linearly embedded with a
  learned position embedding and passed through a pre-norm Transformer encoder (multi-head
  self-attention with 4 heads, the seed's figure, and an MLP); the tokens are reshaped to a map and
  decoded by the cascaded upsampler with skip connections from the CNN levels.
"""

from __future__ import annotations

from typing import Any

import torch
from torch import nn

__all__ = ["MU_MAX", "TransUNet", "UNet", "build"]

MU_MAX = 1.5
"""Largest coefficient answered (SMDRA's rig measures up to about 1.3)."""


def _double(c_in: int, c_out: int) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(c_in, c_out, 3, padding=1, bias=False),
        nn.BatchNorm2d(c_out),
        nn.LeakyReLU(0.1),
        nn.Conv2d(c_out, c_out, 3, padding=1, bias=False),
        nn.BatchNorm2d(c_out),
        nn.LeakyReLU(0.1),
    )


class _Up(nn.Module):
    """Upsample x2, concatenate the skip, two convs."""

    def __init__(self, c_in: int, c_skip: int, c_out: int) -> None:
        super().__init__()
        self.up = nn.ConvTranspose2d(c_in, c_out, 2, stride=2)
        self.conv = _double(c_out + c_skip, c_out)

    def forward(self, x: torch.Tensor, skip: torch.Tensor) -> torch.Tensor:
        return self.conv(torch.cat([self.up(x), skip], dim=1))


class _Heads(nn.Module):
    """1x1 convs: friction (one channel, squashed) and class logits."""

    def __init__(self, c_in: int, classes: int) -> None:
        super().__init__()
        self.mu = nn.Conv2d(c_in, 1, 1)
        self.cls = nn.Conv2d(c_in, classes, 1)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return MU_MAX * torch.sigmoid(self.mu(x)[:, 0]), self.cls(x)


class UNet(nn.Module):
    def __init__(self, width: int = 16, classes: int = 10, channels: int = 4) -> None:
        super().__init__()
        w = width
        self.enc = nn.ModuleList(
            [_double(channels, w), _double(w, 2 * w), _double(2 * w, 4 * w), _double(4 * w, 8 * w)]
        )
        self.pool = nn.MaxPool2d(2)
        self.dec = nn.ModuleList(
            [_Up(8 * w, 4 * w, 4 * w), _Up(4 * w, 2 * w, 2 * w), _Up(2 * w, w, w)]
        )
        self.heads = _Heads(w, classes)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        skips = []
        for k, block in enumerate(self.enc):
            x = block(x if k == 0 else self.pool(x))
            skips.append(x)
        x = skips.pop()
        for up in self.dec:
            x = up(x, skips.pop())
        return self.heads(x)


class _Block(nn.Module):
    """Pre-norm Transformer encoder layer (ViT)."""

    def __init__(self, dim: int, heads: int) -> None:
        super().__init__()
        self.n1, self.n2 = nn.LayerNorm(dim), nn.LayerNorm(dim)
        self.attn = nn.MultiheadAttention(dim, heads, batch_first=True)
        self.mlp = nn.Sequential(nn.Linear(dim, 2 * dim), nn.GELU(), nn.Linear(2 * dim, dim))

    def forward(self, t: torch.Tensor) -> torch.Tensor:
        h = self.n1(t)
        t = t + self.attn(h, h, h, need_weights=False)[0]
        return t + self.mlp(self.n2(t))


class TransUNet(nn.Module):
    def __init__(
        self,
        width: int = 16,
        classes: int = 10,
        channels: int = 4,
        size: int = 64,
        dim: int = 64,
        layers: int = 4,
        heads: int = 4,
    ) -> None:
        super().__init__()
        w = width
        self.enc = nn.ModuleList([_double(channels, w), _double(w, 2 * w), _double(2 * w, 4 * w)])
        self.pool = nn.MaxPool2d(2)
        self.side = size // 8
        self.embed = nn.Conv2d(4 * w, dim, 1)  # 1x1 patches of the 1/8-scale CNN features
        self.pos = nn.Parameter(torch.zeros(1, self.side * self.side, dim))
        nn.init.trunc_normal_(self.pos, std=0.02)
        self.blocks = nn.Sequential(*[_Block(dim, heads) for _ in range(layers)])
        self.norm = nn.LayerNorm(dim)
        self.neck = nn.Sequential(
            nn.Conv2d(dim, 8 * w, 3, padding=1, bias=False),
            nn.BatchNorm2d(8 * w),
            nn.LeakyReLU(0.1),
        )
        self.dec = nn.ModuleList(
            [_Up(8 * w, 4 * w, 4 * w), _Up(4 * w, 2 * w, 2 * w), _Up(2 * w, w, w)]
        )
        self.heads = _Heads(w, classes)

    def forward(self, x: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        skips = []
        for k, block in enumerate(self.enc):
            x = block(x if k == 0 else self.pool(x))
            skips.append(x)
        f = self.embed(self.pool(x))  # (B, dim, S/8, S/8)
        b, d, h, w = f.shape
        if h * w != self.pos.shape[1]:
            raise ValueError(
                f"TransUNet built for {self.side * 8} x {self.side * 8} inputs got "
                f"{h * 8} x {w * 8}"
            )
        t = self.norm(self.blocks(f.flatten(2).transpose(1, 2) + self.pos))
        x = self.neck(t.transpose(1, 2).reshape(b, d, h, w))
        for up in self.dec:
            x = up(x, skips.pop())
        return self.heads(x)


def build(arch: str, **kwargs: Any) -> nn.Module:
    """A fresh network: ``arch`` is ``unet`` or ``transunet``; keyword sizes as the classes'."""
    if arch == "unet":
        return UNet(**kwargs)
    if arch == "transunet":
        return TransUNet(**kwargs)
    raise ValueError(f"unknown dense architecture {arch!r} (valid: unet, transunet)")
