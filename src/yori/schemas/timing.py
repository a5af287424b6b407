"""The ``timing:`` value of a recipe and of a motion step (see :mod:`yori.planning.timing_law`)."""

from __future__ import annotations

from typing import Literal

__all__ = ["TIMING_DESCRIPTION", "TimingLaw"]

TimingLaw = Literal["min_jerk", "toppra", "jerk_time"]
"""How motions are timed: minimum jerk, TOPP-RA (default), or the seed's jerk/time
optimisation (the same names as :data:`yori.planning.timing_law.TIMING_LAWS`)."""

TIMING_DESCRIPTION = (
    "How the motions are timed: min_jerk (quintic), toppra (default: time-optimal within the "
    "velocity, acceleration, jerk and continuous-torque limits with the payload) or jerk_time "
    "(the seed's jerk/time optimisation)."
)
