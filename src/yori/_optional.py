"""Lazy, guarded imports of optional dependencies (one place that names the extras)."""

from __future__ import annotations

import importlib
import sys
from types import ModuleType

from yori.exceptions import MissingExtraError

__all__ = ["require"]

# import name -> (distribution name, extra)
_EXTRAS: dict[str, tuple[str, str]] = {
    "mujoco": ("mujoco", "sim"),
    "placo": ("placo", "placo"),
    "mink": ("mink", "mink"),
    "daqp": ("daqp", "mink"),
    "toppra": ("toppra", "planning"),
    "osqp": ("osqp", "planning"),
    "can": ("python-can", "can"),
    "serial": ("pyserial", "can"),
    "mcap": ("mcap", "mcap"),
    "ompl": ("ompl", "paths"),
    "torch": ("torch", "learning"),
    "PIL": ("pillow", "learning"),
    "mediapipe": ("mediapipe", "pose"),
    "cv2": ("opencv-contrib-python", "pose"),
    "matplotlib": ("matplotlib", "plot"),
    "jsonschema": ("jsonschema", "dev"),
    "imageio": ("imageio", "video"),
    "imageio_ffmpeg": ("imageio-ffmpeg", "video"),
}


def require(module: str) -> ModuleType:
    """Import ``module`` or raise :class:`MissingExtraError` naming the extra that provides it."""
    loaded = sys.modules.get(module)
    if loaded is not None:  # already imported: the 1 kHz simulation asks every tick
        return loaded
    top = module.split(".")[0]
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        dist, extra = _EXTRAS.get(top, (top, "all"))
        raise MissingExtraError(dist, extra) from exc
