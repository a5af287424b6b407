"""One truth: the warm-up through the MuJoCo backend and through the emulated BEAR buses (the
same kitchen behind the firmware models) commands the same torques, tick by tick.

The BEAR path differs only by what the buses do to the state: a reply carries the state before
its command acts (one tick late) and the frames quantise position (1e-6 rad), velocity
(1e-3 rad/s) and current (1e-2 A). Compared at every tick both ran; bound: 0.5 % of each joint's peak torque at every tick.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from yori.commands._execute_backends import make_backend
from yori.engine.cell import Cell

ROOT = Path(__file__).resolve().parents[3]
BOUND = 0.005
"""Largest |tau_bear - tau_sim| per tick as a fraction of the joint's peak torque."""


class _Torques:
    """The run log's joint-command channel, kept in memory (other channels dropped)."""

    def __init__(self) -> None:
        self.t: list[float] = []
        self.tau: list[np.ndarray] = []

    def joint_command(self, t: float, command: Any, applied: Any = None) -> bool:
        self.t.append(t)
        self.tau.append(np.asarray(command.tau_ff, dtype=float).copy())
        return True

    def __getattr__(self, name: str) -> Any:
        return lambda *a, **k: True


def _run(backend: str) -> tuple[str, np.ndarray, np.ndarray]:
    cell = Cell.from_recipe(ROOT / "recipes" / "warmup.yaml")
    args = argparse.Namespace(backend=backend, emulate=True, inject=None)
    log = _Torques()
    result = cell.execute(make_backend(args, cell), log=log, predicted=cell.predict())
    return result.status, np.array(log.t), np.array(log.tau)


@pytest.fixture(scope="module")
def runs() -> dict[str, tuple[str, np.ndarray, np.ndarray]]:
    return {b: _run(b) for b in ("sim", "bear")}


def test_both_backends_complete_the_warmup(runs: dict[str, Any]) -> None:
    assert runs["sim"][0] == "completed"
    assert runs["bear"][0] == "completed"


def test_commanded_torques_agree_tick_by_tick(runs: dict[str, Any]) -> None:
    from yori.robot.description import load_description

    _, t_sim, tau_sim = runs["sim"]
    _, t_bear, tau_bear = runs["bear"]
    # both skip the idle wait (at rest: the BEAR state, one tick late, gets there a little
    # later); compare every tick both ran
    k_sim, k_bear = np.round(t_sim * 1000).astype(int), np.round(t_bear * 1000).astype(int)
    common, i_sim, i_bear = np.intersect1d(k_sim, k_bear, return_indices=True)
    assert len(common) > 3000 and len(common) >= min(len(k_sim), len(k_bear)) - 50
    tau_sim, tau_bear = tau_sim[i_sim], tau_bear[i_bear]
    peak = load_description().effort_limit
    worst = np.abs(tau_bear - tau_sim).max(axis=0) / peak
    assert float(worst.max()) < BOUND, dict(
        zip(load_description().joint_names, worst.round(4), strict=True)
    )
    assert float(np.abs(tau_sim).max()) > 1.0  # gravity load: the comparison is not of zeros
