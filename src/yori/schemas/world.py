"""What a recipe may refer to: :class:`WorldIndex` (names of frames, objects, tools, appliances).

The static checks only need names, so they run against this small frozen index instead of the
full kitchen layout. :func:`index_layout` builds one from a ``yori.kitchen.layout.KitchenLayout``
(through its public API); tests build one directly. Appliance types come from
``yori.hardware.appliances.catalog`` (pure Python, imported lazily).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from yori.hardware.appliances.spec import ApplianceType

__all__ = ["ARMS", "GRASPING_TOOL_TYPES", "WorldIndex", "index_layout"]

ARMS: tuple[str, str] = ("left", "right")


def _frozen(mapping: Mapping[str, Any] | None = None) -> Mapping[str, Any]:
    return MappingProxyType(dict(mapping or {}))


@dataclass(frozen=True)
class WorldIndex:
    """Names a recipe can use, with the little extra the checks need.

    ``appliances`` maps an appliance id (``deep_fryer``) to its catalog type; ``masses`` gives
    object and tool masses in kg (transport payload default); ``grasping_tools`` are the tools
    that can hold an object (``tongs``): an arm wearing another tool cannot grasp.
    """

    frames: frozenset[str] = frozenset()
    objects: frozenset[str] = frozenset()
    tools: frozenset[str] = frozenset()
    appliances: Mapping[str, str] = field(default_factory=_frozen)
    masses: Mapping[str, float] = field(default_factory=_frozen)
    grasping_tools: frozenset[str] = frozenset()
    arms: tuple[str, ...] = ARMS
    source: str = "<kitchen>"

    def names(self, kind: str) -> frozenset[str]:
        """Every valid name of a reference kind (frame, object, tool, holdable, appliance)."""
        if kind == "frame":
            return self.frames
        if kind == "object":
            return self.objects
        if kind == "tool":
            return self.tools
        if kind == "holdable":
            return self.objects | self.tools
        if kind == "target":
            return self.frames | self.objects | self.tools
        if kind == "appliance":
            return frozenset(self.appliances)
        if kind == "arm":
            return frozenset(self.arms)
        raise KeyError(kind)

    def appliance_type(self, appliance: str) -> ApplianceType | None:
        """The catalog entry of appliance ``appliance`` (None if unknown)."""
        from yori.hardware.appliances.catalog import CATALOG

        type_name = self.appliances.get(appliance)
        return CATALOG.get(type_name) if type_name is not None else None


GRASPING_TOOL_TYPES: frozenset[str] = frozenset({"tongs", "spatula"})
"""Tool types that can hold an object (the others are held themselves: basket, pan, pot...)."""


def index_layout(layout: Any, source: str = "<kitchen>") -> WorldIndex:
    """A :class:`WorldIndex` of a ``yori.kitchen.KitchenLayout`` (through its public API)."""
    tools = dict(layout.tools())
    objects = dict(layout.objects())
    masses = {name: float(item.mass) for name, item in {**tools, **objects}.items()}
    return WorldIndex(
        frames=frozenset(layout.frames()),
        objects=frozenset(objects),
        tools=frozenset(tools),
        appliances=_frozen({name: str(m.type) for name, m in layout.appliances().items()}),
        masses=_frozen(masses),
        grasping_tools=frozenset(n for n, t in tools.items() if t.type in GRASPING_TOOL_TYPES),
        source=source,
    )
