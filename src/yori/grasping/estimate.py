"""The grasp's friction coefficient: the shipped estimator's view of the object, or a table value.

``friction: estimate`` (a grasp's default) on an object whose kitchen material names an SMDRA
material looks at it: :func:`~yori.grasping.camera.render_object` renders a box of that
material's texture on SMDRA tile, and :func:`~yori.grasping.camera.estimate_friction` takes the
10 % quantile of the shipped U-Net's friction map over its pixels -- the low quantile, so the
grip errs toward a harder squeeze. The view depends only on the material, so the estimate is
cached per material: in the process, and on disk (``$YORI_CACHE`` or ``~/.cache/yori``,
``friction_estimates.json``) keyed by the texture's and the weights' hashes, so a later
validation does not import torch at all. An object without an SMDRA material, or a machine that
cannot render (no EGL) or lacks torch, uses the material's table coefficient instead; the source
says which.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from yori.exceptions import MissingExtraError

__all__ = ["QUANTILE", "FrictionChoice", "cache_path", "choose_friction", "material_estimate"]

QUANTILE = 0.1
"""The quantile of the estimator's friction map over the object's pixels that the law uses."""


@dataclass(frozen=True)
class FrictionChoice:
    """The coefficient a grasp's force law uses, and where it came from."""

    mu: float
    source: str
    """``recipe``, ``estimate`` or ``table`` (with the reason when the estimate was wanted)."""


def cache_path() -> Path:
    root = os.environ.get("YORI_CACHE") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "yori"
    )
    return Path(root) / "friction_estimates.json"


def _key(material: str) -> str:
    from yori.grasping.camera import VIEW_SIZE
    from yori.learning.materials import material as smdra_material
    from yori.learning.shipped import SHIPPED_SHA256, file_sha256

    texture = file_sha256(smdra_material(material).texture)
    return f"{material}|{texture[:16]}|{SHIPPED_SHA256[:16]}|{VIEW_SIZE}|{QUANTILE}"


@lru_cache(maxsize=32)
def material_estimate(material: str) -> float:
    """The shipped estimator's coefficient for SMDRA ``material`` (module docstring); a
    :class:`MissingExtraError` when rendering or torch is unavailable."""
    key = _key(material)
    path = cache_path()
    try:
        cached = json.loads(path.read_text())
    except (OSError, ValueError):
        cached = {}
    if isinstance(cached, dict) and isinstance(cached.get(key), float):
        return float(cached[key])
    from yori.grasping.camera import estimate_friction, render_object

    mu = estimate_friction(render_object(material), quantile=QUANTILE)
    cached = cached if isinstance(cached, dict) else {}
    cached[key] = mu
    try:  # best effort: a read-only home only costs the next run the estimate again
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(cached, indent=1, sort_keys=True) + "\n")
        os.replace(tmp, path)
    except OSError:
        pass
    return mu


def choose_friction(requested: float | str, smdra: str | None, table_mu: float) -> FrictionChoice:
    """The law's coefficient for a grasp that asks for ``requested`` (a number or
    ``estimate``) on an object of SMDRA material ``smdra`` (or None) whose table value is
    ``table_mu``."""
    if not isinstance(requested, str):
        return FrictionChoice(float(requested), "recipe")
    if smdra is None:
        return FrictionChoice(table_mu, "table")
    try:
        return FrictionChoice(material_estimate(smdra), "estimate")
    except MissingExtraError as exc:
        return FrictionChoice(table_mu, f"table (no estimate: {exc})")
