"""What an author can change when a motion goes over a velocity, acceleration or jerk limit.

They scale with a uniform speed-up of the motion to the power 1, 2 and 3, so the slow-down that
keeps a segment within a limit is ``(limit / value) ** (1 / power)``. A toss's stroke is
time-scaled by its frequency (its envelope counts periods), so for the stroke the hint is the
largest frequency at the written amplitude, exact to the 0.01 Hz it is rounded down to.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["slower"]

_ORDER = {"velocity": 1, "acceleration": 2, "jerk": 3}
"""How each kinematic quantity scales with a uniform speed-up of a motion (its power)."""


def slower(call: Any, label: str, kind: str, value: float, limit: float) -> str:
    """How much slower the segment must go to keep within a velocity, acceleration or jerk
    limit (they scale with the speed to the power 1, 2, 3): a toss's stroke as the largest
    frequency at its amplitude (the stroke is time-scaled by the frequency), else as a factor."""
    order = _ORDER.get(kind)
    if order is None or value == 0.0:
        return ""
    factor = (abs(limit) / abs(value)) ** (1.0 / order)
    if call.skill == "toss" and label.startswith("toss"):
        most = np.floor(float(call.params.frequency) * factor * 100.0) / 100.0
        return f"; at this amplitude the toss keeps within it up to {most:.2f} Hz"
    return f"; {1.0 / factor:.2f}x slower it would keep within it (a longer duration)"
