"""Saving and loading trained receive policies; the shipped weights and their hashes.

A policy file is one ``torch.save`` of a dict: ``kind`` (``diffusion`` or ``lpt``), the state
dict, the normaliser, the ready pose ``q0`` and the wanted return (LPT). It is loaded with
``weights_only=True`` (no unpickling of code). The weights shipped in this package
(``weights/*.pt``) are checked against ``weights/SHA256SUMS`` before loading.
"""

from __future__ import annotations

import hashlib
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.exceptions import InvalidInputError, YoriError
from yori.learning.receive.episodes import Normaliser

__all__ = ["KINDS", "LoadedPolicy", "load_policy", "save_policy", "sha256", "shipped"]

KINDS = ("diffusion", "lpt")
WEIGHTS = Path(__file__).resolve().parent / "weights"


@dataclass(frozen=True)
class LoadedPolicy:
    kind: str
    model: Any
    norm: Normaliser
    q0: NDArray[np.float64]
    target_return: float


def sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def save_policy(
    path: str | Path, kind: str, model: Any, norm: Normaliser, q0: Any, target_return: float = 0.0
) -> None:
    torch = require("torch")
    blob = {
        "kind": kind,
        "state": model.state_dict(),
        "norm": norm.to_dict(),
        "q0": [float(x) for x in q0],
        "target_return": float(target_return),
    }
    torch.save(blob, Path(path))


def load_policy(path: str | Path) -> LoadedPolicy:
    """A policy saved by :func:`save_policy`; a clear error for anything else."""
    torch = require("torch")
    from yori.learning.receive.diffusion import build_diffusion
    from yori.learning.receive.lpt import build_lpt

    p = Path(path)
    if not p.is_file():
        raise InvalidInputError(f"no policy file at {p} (make one with 'yori-cli policy train')")
    try:
        blob = torch.load(p, map_location="cpu", weights_only=True)
        kind = blob["kind"]
        model = build_diffusion() if kind == "diffusion" else build_lpt()
        if kind not in KINDS:
            raise KeyError(f"kind {kind!r}")
        model.load_state_dict(blob["state"])
        norm = Normaliser.from_dict(blob["norm"])
    except (
        RuntimeError,
        KeyError,
        OSError,
        TypeError,
        ValueError,
        EOFError,
        pickle.UnpicklingError,
    ) as exc:
        raise InvalidInputError(f"{p} is not a receive policy file: {exc}") from None
    return LoadedPolicy(
        kind, model.eval(), norm, np.asarray(blob["q0"], dtype=float), float(blob["target_return"])
    )


def shipped(kind: str) -> LoadedPolicy:
    """The policy shipped with YORI, hash-checked against ``weights/SHA256SUMS``."""
    if kind not in KINDS:
        raise InvalidInputError(
            f"unknown receive policy {kind!r}; learned ones: {', '.join(KINDS)}"
        )
    path = WEIGHTS / f"{kind}.pt"
    sums = WEIGHTS / "SHA256SUMS"
    if not path.is_file() or not sums.is_file():
        raise YoriError(f"the shipped {kind} weights are missing from the installation ({path})")
    want = {n: h for h, n in (line.split() for line in sums.read_text().splitlines() if line)}
    got = sha256(path)
    if want.get(path.name) != got:
        raise YoriError(
            f"the shipped {kind} weights {path.name} do not match SHA256SUMS "
            f"(expected {want.get(path.name)}, got {got}): the installation is damaged"
        )
    return load_policy(path)
