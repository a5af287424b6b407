"""Shared set-up of the control tests: a sim at the first sequence point, a quick runner."""

from __future__ import annotations

import numpy as np

from yori.control.controller import Controller
from yori.control.experiments import TRACKING_SEQUENCE, TrackingErrors, tracking_errors
from yori.control.loop import ControlLoop, LoopResult
from yori.control.reference import ReferenceSource
from yori.control.safety import SafetyGuard
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel

N = 11


def start_q(point: tuple[float, ...] = TRACKING_SEQUENCE[0]) -> np.ndarray:
    q = np.zeros(N)
    q[: len(point)] = point
    return q


def run(
    controller: Controller,
    reference: ReferenceSource,
    options: SimOptions | None = None,
    q0: np.ndarray | None = None,
    guard: SafetyGuard | None = None,
) -> LoopResult:
    with MujocoBackend(options, q0=start_q() if q0 is None else q0) as sim:
        return ControlLoop(sim, guard, record=True).run(controller, reference)


def errors(model: RobotModel, result: LoopResult) -> TrackingErrors:
    assert result.recording is not None
    return tracking_errors(model, result.recording)
