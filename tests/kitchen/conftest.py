"""Shared fixtures: the default layout and scenes compiled with MuJoCo."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.kitchen import KitchenLayout, load_default_layout

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def layout() -> KitchenLayout:
    return load_default_layout()


@pytest.fixture(scope="session")
def mujoco():  # type: ignore[no-untyped-def]
    return pytest.importorskip("mujoco")
