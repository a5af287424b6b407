"""Shared fixtures: one robot model per session (pinocchio models are cheap but not free)."""

from __future__ import annotations

import numpy as np
import pytest

from yori.robot.description import RobotDescription, load_description
from yori.robot.model import RobotModel


@pytest.fixture(scope="session")
def description() -> RobotDescription:
    return load_description()


@pytest.fixture(scope="session")
def robot() -> RobotModel:
    return RobotModel.load()


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)
