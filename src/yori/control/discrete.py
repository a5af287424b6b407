"""What a sampled torque loop with one tick of measurement delay can hold.

A velocity feedback ``tau = -D dq`` on joints of inertia ``M`` acts, per mode of the pencil
``(D, M)`` (``D v = lambda M v``), as ``dq[k+1] = dq[k] - a dq[k-d]`` with ``a = lambda dt``.
Without delay (``d = 0``, the direct MuJoCo backend) the loop is stable for ``a < 2``; with the
one tick the BEAR buses add (a reply carries the state measured before its command acts,
``d = 1``) only for ``a < 1``, and at ``a -> 1`` the poles reach the unit circle at +-60 deg:
an oscillation at a sixth of the loop rate that grows until a torque limit trips. A task-space
damping sized for an arm of 2 kg reflects onto the Koala wrist (0.0015 kg m^2) as ``a ~ 1.3``.

:func:`damping_excess` returns the part of ``D`` above :data:`DAMPING_STEP_LIMIT` per mode,
so a controller can take it back out: the slow modes keep their damping untouched, the fast
ones get the most damping a delayed loop holds with margin (poles at ``|z| = sqrt(a)``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["DAMPING_STEP_LIMIT", "damping_excess", "damping_steps"]

FloatArray = NDArray[np.float64]

DAMPING_STEP_LIMIT = 0.5
"""Largest ``lambda dt`` of any mode of the joint-space damping: half the one-tick-delay
stability bound (poles at ``|z| = 0.71``, decaying within 10 ticks)."""


def _whitened(mass: FloatArray, damping: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(L, eigenvalues, eigenvectors) of ``L^-1 D L^-T`` with ``M = L L^T``."""
    chol = np.linalg.cholesky(mass)
    inv = np.linalg.inv(chol)
    sym = inv @ damping @ inv.T
    lam, vec = np.linalg.eigh(0.5 * (sym + sym.T))
    return np.asarray(chol, dtype=float), np.asarray(lam, dtype=float), np.asarray(vec, dtype=float)


def damping_steps(mass: FloatArray, damping: FloatArray, dt: float) -> FloatArray:
    """``lambda dt`` of every mode of the pencil ``(damping, mass)``, ascending."""
    return np.asarray(_whitened(mass, damping)[1] * dt, dtype=float)


def damping_excess(
    mass: FloatArray, damping: FloatArray, dt: float, limit: float = DAMPING_STEP_LIMIT
) -> FloatArray | None:
    """The joint-space damping (N m s/rad) above ``limit / dt`` per mode, or None if none is.

    ``damping - damping_excess(...)`` has the eigenvectors of ``(damping, mass)`` and their
    eigenvalues clipped to ``limit / dt``.
    """
    chol, lam, vec = _whitened(mass, damping)
    over = lam - limit / dt
    if not np.any(over > 0.0):
        return None
    w = chol @ vec[:, over > 0.0]
    return np.asarray((w * over[over > 0.0]) @ w.T, dtype=float)
