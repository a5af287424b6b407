"""One seeded OMPL query: RRTConnect in a box of joint space, then deterministic shortcutting.

Only this module touches OMPL (imported lazily: the ``paths`` extra). Determinism: OMPL seeds
every random generator it creates from one global seed sequence, so the seed is reset right
before the query's objects (space, planner, samplers, simplifier) are created; the simplifier
runs a fixed number of rounds (no time limit), so the same query gives the same path.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from yori._optional import require

__all__ = ["rrt_connect"]

FloatArray = NDArray[np.float64]
SIMPLIFY_ROUNDS = 3
"""Rounds of vertex reduction + partial shortcutting (each stops early when nothing changes)."""


def _seed(seed: int) -> None:
    """Reset OMPL's seed sequence (quietly: OMPL logs an error when a sequence had started,
    though re-seeding it is exactly what makes the next query repeat)."""
    ou = require("ompl.util")
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(max(1, int(seed)))
    finally:
        ou.setLogLevel(level)


def rrt_connect(
    lower: FloatArray,
    upper: FloatArray,
    valid: Callable[[FloatArray], bool],
    start: FloatArray,
    goal: FloatArray,
    *,
    budget: float,
    seed: int,
    motion_step: float,
) -> tuple[list[FloatArray] | None, int]:
    """A simplified path from ``start`` to ``goal`` inside the box [lower, upper] whose states
    pass ``valid`` (motions checked every ``motion_step`` rad, Euclidean), and the number of
    states RRTConnect's path had before simplification; (None, 0) when the search ran out of
    ``budget`` seconds. The caller has checked start and goal themselves."""
    ob = require("ompl.base")
    og = require("ompl.geometric")
    n = len(lower)
    _seed(seed)
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, float(lower[i]))
        bounds.setHigh(i, float(upper[i]))
    space.setBounds(bounds)
    si = ob.SpaceInformation(space)
    si.setStateValidityChecker(lambda s: valid(np.fromiter((s[i] for i in range(n)), float, n)))
    si.setStateValidityCheckingResolution(min(0.5, motion_step / si.getMaximumExtent()))
    si.setup()
    setup = og.SimpleSetup(si)
    a, b = si.allocState(), si.allocState()
    for i in range(n):
        a[i], b[i] = float(start[i]), float(goal[i])
    setup.setStartAndGoalStates(a, b)
    setup.setPlanner(og.RRTConnect(si))
    ou = require("ompl.util")
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_WARN)  # no per-query progress lines
    try:
        status = setup.solve(float(max(budget, 1e-3)))
    finally:
        ou.setLogLevel(level)
    if not (setup.haveExactSolutionPath() and bool(status)):
        return None, 0
    path = setup.getSolutionPath()
    raw = path.getStateCount()
    simplifier = og.PathSimplifier(si)
    for _ in range(SIMPLIFY_ROUNDS):
        changed = simplifier.reduceVertices(path)
        changed = simplifier.partialShortcutPath(path) or changed
        if not changed:
            break
    simplifier.collapseCloseVertices(path)
    states = [np.fromiter((s[i] for i in range(n)), float, n) for s in path.getStates()]
    states[0], states[-1] = np.array(start, dtype=float), np.array(goal, dtype=float)
    return states, raw
