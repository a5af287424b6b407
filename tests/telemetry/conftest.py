"""Fixtures of the telemetry tests: one synthetic run log per module."""

from __future__ import annotations

import pytest

from yori.robot.description import RobotDescription
from yori.robot.model import RobotModel

from .synthetic import SyntheticRun, write_run


@pytest.fixture(scope="module")
def synthetic_run(
    tmp_path_factory: pytest.TempPathFactory, description: RobotDescription, robot: RobotModel
) -> SyntheticRun:
    path = tmp_path_factory.mktemp("telemetry") / "synthetic.mcap"
    return write_run(path, description, robot, digits=17)  # exact float64: values compare equal
