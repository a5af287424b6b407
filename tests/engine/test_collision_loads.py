"""Plan-time collision checking of carried loads against the other arm (and its load)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.cell import Cell

pytest.importorskip("mujoco")
ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def cell() -> Cell:
    return Cell.from_recipe(ROOT / "recipes" / "warmup.yaml")


def _at_right_hand(cell: Cell, q: np.ndarray) -> np.ndarray:
    """A world pose putting a basket's body through the right arm's tool changer."""
    ctx = cell.context()
    T = ctx.tcp("right", q).copy()
    T[:3, :3] = np.eye(3)
    T[2, 3] -= 0.12  # the tool changer sits about 0.1 m above the tool point
    return T


def _contacts(cell: Cell, holders: dict[str, str] | None) -> list:  # type: ignore[type-arg]
    """Contacts with the robot at zero and the fry basket through its right tool changer."""
    checker = cell.collisions()
    checker.reset()
    q = np.zeros(cell.robot.nq)
    return checker.contacts(q, {"fry_basket": _at_right_hand(cell, q)}, holders=holders)


def test_a_load_held_by_one_arm_through_the_other_arm_is_a_contact(cell: Cell) -> None:
    found = _contacts(cell, {"fry_basket": "left"})
    assert any(
        c.robot_geom.startswith("fry_basket") and c.other_geom.startswith("right_") for c in found
    )
    assert all(c.depth > 0.0 for c in found)


def test_without_knowing_the_holder_the_load_only_meets_the_cell(cell: Cell) -> None:
    assert not any(c.other_geom.startswith("right_") for c in _contacts(cell, None))


def test_a_load_in_the_holding_arms_own_hand_is_not_a_contact(cell: Cell) -> None:
    found = _contacts(cell, {"fry_basket": "right"})
    assert not any(c.other_geom.startswith("right_") for c in found)
