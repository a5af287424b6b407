"""Where the packaged model files live (works from a checkout and after ``pip install``)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

__all__ = ["model_dir", "models_root"]


def models_root() -> Path:
    """The ``yori/models`` package-data folder."""
    return Path(str(resources.files("yori") / "models"))


def model_dir(name: str = "yori_dual_arm") -> Path:
    """The folder of one packaged model (``robot.xml``, ``robot.urdf``, ``scene.xml``, ...)."""
    return models_root() / name
