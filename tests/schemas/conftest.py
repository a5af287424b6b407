"""Fixtures for the recipe-language tests: a small kitchen index and a recipe writer."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from yori.schemas.world import WorldIndex


@pytest.fixture
def world() -> WorldIndex:
    """A tiny kitchen: one fryer, one cooktop, a spice dispenser, a few tools and objects."""
    return WorldIndex(
        frames=frozenset({"shelf.slot_1", "deep_fryer.basket_mount", "cooktop.pan_mount"}),
        objects=frozenset({"steak", "plate_1", "fries"}),
        tools=frozenset({"tongs", "fry_basket", "squeegee", "induction_pan"}),
        appliances={
            "deep_fryer": "deep_fryer",
            "cooktop": "induction_cooktop",
            "spice_dispenser": "spice_dispenser",
        },
        masses={"fry_basket": 0.6, "steak": 0.25},
        grasping_tools=frozenset({"tongs"}),
    )


@pytest.fixture
def write(tmp_path: Path) -> Callable[..., Path]:
    """Write ``text`` to ``tmp_path/name`` (sub-folders created) and return the path."""

    def _write(name: str, text: str) -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        return path

    return _write


HEADER = "yori: 1\nkind: recipe\nname: t\nsteps:\n"
