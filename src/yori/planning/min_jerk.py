"""Minimum-jerk trajectories: point to point, and through via points in both seed variants.

Point to point (Flash and Hogan 1985): the quintic minimising the integral of squared jerk
between rest states, ``q(t) = q0 + (q1 - q0)(10 tau^3 - 15 tau^4 + 6 tau^5)``, ``tau = t / T``
(general boundary velocities/accelerations give the quintic Hermite segment).

Via points (seed 2.4.2, Figs. 2.39/2.40):

- :func:`min_jerk_stop_at_vias`: the point-to-point law applied per segment, stopping (zero
  velocity and acceleration) at each via point; each segment gets its shortest duration.
- :func:`min_jerk_through_vias`: one C2 piecewise quintic through the via points whose via
  velocities and accelerations minimise the total squared jerk (a linear least-squares problem,
  per joint, for given segment times) and whose segment-time split minimises it too (the
  optimum split is scale-free since the jerk integral scales as T^-5); the total time is then the
  shortest that fits the limits.

Without an explicit duration, every planner here picks the shortest duration within the given
velocity, acceleration, jerk and (with a model) RNEA torque limits (:func:`fit_duration`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError
from yori.planning.limits import JointLimits
from yori.planning.timing import fit_duration
from yori.planning.trajectory import Trajectory, concatenate, quintic_hermite_coefficients
from yori.robot.model import RobotModel

__all__ = [
    "PEAK_ACCELERATION",
    "PEAK_JERK",
    "PEAK_VELOCITY",
    "min_jerk",
    "min_jerk_profile",
    "min_jerk_stop_at_vias",
    "min_jerk_through_vias",
    "optimal_fractions",
    "through_vias_coefficients",
]

FloatArray = NDArray[np.float64]

PEAK_VELOCITY = 1.875
"""Peak speed |ds/dt| of the unit minimum-jerk profile ``10 t^3 - 15 t^4 + 6 t^5``."""
PEAK_ACCELERATION = 5.773502691896258
"""Its peak acceleration (``10 sqrt(3) / 3``)."""
PEAK_JERK = 60.0
"""Its peak jerk."""

#: Gram matrix of the squared third derivative of ``c3 s^3 + c4 s^4 + c5 s^5`` on [0, 1].
_G = np.array([[36.0, 72.0, 120.0], [72.0, 192.0, 360.0], [120.0, 360.0, 720.0]])


def min_jerk_profile(tau: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """The normalised rest-to-rest profile s(tau) and its first three tau-derivatives."""
    t = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    s = t**3 * (10.0 - 15.0 * t + 6.0 * t * t)  # 10 t^3 - 15 t^4 + 6 t^5
    ds = 30 * t**2 - 60 * t**3 + 30 * t**4
    dds = 60 * t - 180 * t**2 + 120 * t**3
    ddds = 60 - 360 * t + 360 * t**2
    return s, ds, dds, ddds


def _knots(T: float, dt: float) -> FloatArray:
    k = max(2, int(np.ceil(T / dt - 1e-9)))
    return np.linspace(0.0, T, k + 1)


def _segments_trajectory(
    coeffs: FloatArray,
    durations: FloatArray,
    joint_names: Sequence[str],
    dt: float,
    held_q: ArrayLike | None,
    label: str,
) -> Trajectory:
    """Sample piecewise quintics ``coeffs`` (S, n, 6) in s with segment ``durations`` (S,)."""
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    t = _knots(float(starts[-1]), dt)
    t = np.unique(np.concatenate([t, starts]))
    seg = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(durations) - 1)
    hq = None if held_q is None else np.asarray(held_q, dtype=float)
    if len(durations) == 1 and not np.any(coeffs[..., 1:]):  # at rest throughout (a hold):
        q = np.tile(coeffs[0, :, 0] + 0.0, (t.size, 1))  # the numbers the sums below give
        zero = np.zeros_like(q)  # (c0 + 0 s + ... = c0, derivatives 0) without the (N, n, 6)
        return Trajectory(t, q, zero, zero, zero, tuple(joint_names), hq, label)  # power table
    h = durations[seg][:, None]
    s = ((t - starts[seg])[:, None]) / h
    c = coeffs[seg]
    pw = np.stack([np.ones_like(s), s, s**2, s**3, s**4, s**5], axis=-1)
    q = np.sum(c * pw, axis=-1)
    dq = np.sum(c[..., 1:] * pw[..., :5] * np.arange(1, 6), axis=-1) / h
    ddq = np.sum(c[..., 2:] * pw[..., :4] * np.array([2, 6, 12, 20]), axis=-1) / h**2
    jerk = np.sum(c[..., 3:] * pw[..., :3] * np.array([6, 24, 60]), axis=-1) / h**3
    return Trajectory(t, q, dq, ddq, jerk, tuple(joint_names), hq, label)


def min_jerk(
    q0: ArrayLike,
    q1: ArrayLike,
    joint_names: Sequence[str],
    duration: float | None = None,
    *,
    limits: JointLimits | None = None,
    model: RobotModel | None = None,
    held_q: ArrayLike | None = None,
    dt: float = 0.005,
    label: str = "minimum jerk",
) -> Trajectory:
    """Rest-to-rest minimum-jerk motion from ``q0`` to ``q1``.

    ``duration`` None: the shortest within ``limits`` (required then; torque with ``model``).
    """
    a, b = np.asarray(q0, dtype=float), np.asarray(q1, dtype=float)
    if a.shape != b.shape or a.shape != (len(joint_names),):
        raise InvalidInputError(f"min_jerk: q0 and q1 need {len(joint_names)} values")
    z = np.zeros_like(a)
    c = quintic_hermite_coefficients(a, z, z, b, z, z, np.ones(1))[None]

    def build(T: float) -> Trajectory:
        return _segments_trajectory(c, np.array([T]), joint_names, dt, held_q, label)

    return _timed(build, duration, limits, model)


def _timed(
    build: Callable[[float], Trajectory],
    duration: float | None,
    limits: JointLimits | None,
    model: RobotModel | None,
) -> Trajectory:
    if duration is not None:
        if duration <= 0.0:
            raise InvalidInputError(f"duration must be positive, got {duration}")
        return build(float(duration))
    if limits is None:
        raise InvalidInputError("give a duration or the limits to choose it")
    return fit_duration(build, limits, model)


def min_jerk_stop_at_vias(
    waypoints: ArrayLike,
    joint_names: Sequence[str],
    *,
    durations: Sequence[float] | None = None,
    limits: JointLimits | None = None,
    model: RobotModel | None = None,
    held_q: ArrayLike | None = None,
    dt: float = 0.005,
    label: str = "minimum jerk (stop at via)",
) -> Trajectory:
    """Point-to-point minimum jerk between consecutive waypoints (K, n), at rest at each one."""
    wp = np.asarray(waypoints, dtype=float)
    if wp.ndim != 2 or wp.shape[0] < 2:
        raise InvalidInputError("waypoints must be a (K >= 2, n) array")
    if durations is not None and len(durations) != wp.shape[0] - 1:
        raise InvalidInputError(f"need {wp.shape[0] - 1} segment durations")
    parts = [
        min_jerk(
            wp[k],
            wp[k + 1],
            joint_names,
            None if durations is None else durations[k],
            limits=limits,
            model=model,
            held_q=held_q,
            dt=dt,
        )
        for k in range(wp.shape[0] - 1)
    ]
    return concatenate(parts, label=label)


def through_vias_coefficients(
    waypoints: FloatArray, durations: FloatArray
) -> tuple[FloatArray, float]:
    """Piecewise quintics (S, n, 6) through ``waypoints`` (at rest at both ends) minimising
    the total squared jerk over the via velocities/accelerations; and that jerk integral."""
    K, n = waypoints.shape
    S = K - 1
    m = K - 2  # interior points, unknowns v_k, a_k per joint
    h = np.asarray(durations, dtype=float)

    def coeffs(x: FloatArray) -> FloatArray:  # x (2m, n) -> (S, n, 6)
        v = np.vstack([np.zeros((1, n)), x[:m], np.zeros((1, n))])
        a = np.vstack([np.zeros((1, n)), x[m:], np.zeros((1, n))])
        return quintic_hermite_coefficients(
            waypoints[:-1], v[:-1], a[:-1], waypoints[1:], v[1:], a[1:], h[:, None]
        )

    def jerk_cost(c: FloatArray) -> FloatArray:  # per joint
        c3 = c[..., 3:]
        return np.einsum("snk,kl,snl,s->n", c3, _G, c3, 1.0 / h**5)

    if m == 0:
        c0 = coeffs(np.zeros((0, n)))
        return c0, float(np.sum(jerk_cost(c0)))
    # The map x -> c[..., 3:] is affine and the same for every joint: L (S*3, 2m) and b.
    base = coeffs(np.zeros((2 * m, n)))[..., 3:]  # (S, n, 3)
    L = np.zeros((S, 3, 2 * m))
    for k in range(2 * m):
        e = np.zeros((2 * m, n))
        e[k] = 1.0
        L[:, :, k] = (coeffs(e)[..., 3:] - base)[:, 0, :]
    W = np.zeros((S * 3, S * 3))
    for s in range(S):
        W[3 * s : 3 * s + 3, 3 * s : 3 * s + 3] = _G / h[s] ** 5
    Lf = L.reshape(S * 3, 2 * m)
    bf = base.transpose(0, 2, 1).reshape(S * 3, n)
    H = Lf.T @ W @ Lf
    x = np.linalg.solve(H, -Lf.T @ W @ bf)
    c = coeffs(x)
    return c, float(np.sum(jerk_cost(c)))


def min_jerk_through_vias(
    waypoints: ArrayLike,
    joint_names: Sequence[str],
    *,
    fractions: Sequence[float] | None = None,
    duration: float | None = None,
    limits: JointLimits | None = None,
    model: RobotModel | None = None,
    held_q: ArrayLike | None = None,
    dt: float = 0.005,
    label: str = "minimum jerk (through via)",
) -> Trajectory:
    """A smooth minimum-jerk motion through ``waypoints`` (K, n) without stopping at vias.

    ``fractions`` (K-1, summing to 1) fixes the segment-time split; default: optimised.
    """
    wp = np.asarray(waypoints, dtype=float)
    if wp.ndim != 2 or wp.shape[0] < 2 or wp.shape[1] != len(joint_names):
        raise InvalidInputError(f"waypoints must be a (K >= 2, {len(joint_names)}) array")
    S = wp.shape[0] - 1
    if fractions is not None:
        f = np.asarray(fractions, dtype=float)
        if f.shape != (S,) or np.any(f <= 0):
            raise InvalidInputError(f"need {S} positive segment fractions")
        f = f / f.sum()
    else:
        f = optimal_fractions(wp)

    def build(T: float) -> Trajectory:
        c, _ = through_vias_coefficients(wp, f * T)
        return _segments_trajectory(c, f * T, joint_names, dt, held_q, label)

    return _timed(build, duration, limits, model)


def optimal_fractions(wp: FloatArray) -> FloatArray:
    """The segment-time split minimising the squared-jerk integral at unit total time."""
    S = wp.shape[0] - 1
    if S == 1:
        return np.ones(1)
    dist = np.linalg.norm(np.diff(wp, axis=0), axis=1) + 1e-9
    f0 = dist**0.5 / np.sum(dist**0.5)

    def cost(z: FloatArray) -> float:
        f = np.exp(z) / np.sum(np.exp(z))
        return through_vias_coefficients(wp, f)[1]

    from scipy.optimize import minimize  # only here: importing it costs ~0.3 s

    res = minimize(cost, np.log(f0), method="Nelder-Mead", options={"xatol": 1e-6, "fatol": 1e-9})
    z = res.x
    return np.asarray(np.exp(z) / np.sum(np.exp(z)), dtype=float)
