"""Where the kitchen's packaged files live, and regenerating them from a layout.

``python -m yori.kitchen.paths`` (or ``yori-cli kitchen generate``) rewrites the shipped
``models/yori_kitchen/{cell,scene}.xml`` from the default layout; a test keeps them in sync.
"""

from __future__ import annotations

from pathlib import Path

from yori.kitchen.layout import KitchenLayout
from yori.kitchen.loader import load_default_layout
from yori.robot.paths import model_dir as _model_dir

__all__ = ["cell_path", "generate", "model_dir", "robot_xml_path", "scene_path"]


def model_dir() -> Path:
    """The packaged kitchen model folder (``yori/models/yori_kitchen``)."""
    return _model_dir("yori_kitchen")


def scene_path() -> Path:
    """The shipped kitchen scene: the robot in the default cell."""
    return model_dir() / "scene.xml"


def cell_path() -> Path:
    """The shipped cell without the robot."""
    return model_dir() / "cell.xml"


def robot_xml_path() -> Path:
    """The robot MJCF the kitchen scene includes."""
    return _model_dir("yori_dual_arm") / "robot.xml"


def generate(
    layout: KitchenLayout | None = None,
    out_dir: Path | None = None,
    robot_xml: Path | None = None,
) -> tuple[Path, Path]:
    """Write ``cell.xml`` and ``scene.xml`` for ``layout`` (default: the shipped files)."""
    from yori.kitchen.mjcf import write_scene

    return write_scene(
        layout or load_default_layout(), out_dir or model_dir(), robot_xml or robot_xml_path()
    )


if __name__ == "__main__":  # pragma: no cover
    for path in generate():
        print(path)
