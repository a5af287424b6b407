"""The YORI kitchen cell: layout model, loader and MJCF scene generator (seed chapter 3).

Importing this package is cheap (pydantic + numpy only); the scene generator writes XML text
with the standard library and imports nothing heavy.
"""

from __future__ import annotations

from yori.kitchen.errors import KitchenLayoutError
from yori.kitchen.frames import Frame, FrameKind, site_name
from yori.kitchen.layout import (
    MODULE_TYPES,
    OBJECT_TYPES,
    TOOL_TYPES,
    FrameSpec,
    GraspSpec,
    KitchenLayout,
    Material,
    ModuleSpec,
    ObjectSpec,
    Placement,
    RingSpec,
    RobotPlacement,
    ToolSpec,
)
from yori.kitchen.loader import default_layout_path, load_default_layout, load_layout, parse_layout

__all__ = [
    "MODULE_TYPES",
    "OBJECT_TYPES",
    "TOOL_TYPES",
    "Frame",
    "FrameKind",
    "FrameSpec",
    "GraspSpec",
    "KitchenLayout",
    "KitchenLayoutError",
    "Material",
    "ModuleSpec",
    "ObjectSpec",
    "Placement",
    "RingSpec",
    "RobotPlacement",
    "ToolSpec",
    "default_layout_path",
    "load_default_layout",
    "load_layout",
    "parse_layout",
    "site_name",
]
