"""`Downsampler`: at most one sample per period per key, by the samples' own time, jitter-tolerant.

A sample is kept when at least ``period - 0.75 dt`` passed since the last kept one, ``dt``
being the source's mean sample interval (an exponential average, capped at ``period``):
exact 1 kHz ticks kept at 250 Hz give 0, 4, 8 ms; a jittery 1 kHz hardware loop kept at 1 kHz
keeps a tick that comes 0.5 ms after the previous one (from the second tick on, once ``dt`` is
known). A step back in time restarts the key. ``period`` 0 keeps everything.
"""

from __future__ import annotations

__all__ = ["Downsampler", "downsamplers"]


def downsamplers(**rates: float | None) -> dict[str, Downsampler]:
    """One :class:`Downsampler` per named rate (Hz; None keeps every sample).

    Raises :class:`~yori.exceptions.InvalidInputError` for a rate that is not positive."""
    from yori.exceptions import InvalidInputError

    for name, rate in rates.items():
        if rate is not None and not rate > 0:
            raise InvalidInputError(f"{name}_rate must be positive or None, got {rate}")
    return {k: Downsampler(1.0 / r if r else 0.0) for k, r in rates.items()}


class Downsampler:
    def __init__(self, period: float) -> None:
        self.period = period
        self._state: dict[str, list[float]] = {}  # key -> [last kept t, last offered t, mean dt]

    def due(self, key: str, t: float) -> bool:
        """Offer a sample at ``t``; True if it is to be kept (and then counts as kept)."""
        period = self.period
        if period <= 0.0:
            return True
        st = self._state.get(key)
        if st is None:
            self._state[key] = [t, t, 0.0]
            return True
        last_kept, last_offered, dt = st
        gap = t - last_offered
        if gap < 0.0:
            st[:] = [t, t, dt]
            return True
        if gap > 0.0:
            gap = min(gap, period)
            dt = gap if dt == 0.0 else dt + 0.05 * (gap - dt)
        st[1], st[2] = t, dt
        if t - last_kept < period - 0.75 * dt - 1e-9 * period:
            return False
        st[0] = t
        return True

    def keep(self, key: str, t: float) -> None:
        """Count a sample at ``t`` as kept although :meth:`due` said no (a forced write)."""
        st = self._state.get(key)
        if st is not None:
            st[0] = t
