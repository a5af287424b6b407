"""The typed joint trajectory every planner returns.

A :class:`Trajectory` is a sequence of knots (times, q, dq, ddq, jerk) for an ordered set of
joints (``joint_names``, a subset of the robot's 11). Between knots it is the piecewise-quintic
Hermite interpolant matching q, dq and ddq at both ends (:meth:`Trajectory.sample`), so a
planner's samples become a C2 motion. Joints not in the trajectory are held at ``held_q`` (an
11-vector, default the home pose) for the dynamics: :meth:`torques` runs RNEA on the full
robot and returns the trajectory's joints.

:meth:`check_limits` compares the knots with a :class:`~yori.planning.limits.JointLimits`
(position, velocity, acceleration, jerk and -- given a model -- RNEA torque) and reports the
tightest sample of each kind, with joint, time and margin.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from yori.exceptions import InvalidInputError
from yori.planning.limits import JointLimits, LimitKind, LimitMargin, LimitReport

if TYPE_CHECKING:
    from yori.robot.model import RobotModel

__all__ = ["Trajectory", "concatenate", "quintic_hermite_coefficients"]

FloatArray = NDArray[np.float64]


def quintic_hermite_coefficients(
    q0: FloatArray,
    v0: FloatArray,
    a0: FloatArray,
    q1: FloatArray,
    v1: FloatArray,
    a1: FloatArray,
    h: FloatArray,
) -> FloatArray:
    """Coefficients c[..., k] of ``p(s) = sum_k c_k s^k``, s in [0, 1], over a step of ``h`` s.

    ``p`` matches (q0, v0, a0) at s = 0 and (q1, v1, a1) at s = 1 in time units (the time
    derivatives are ``p'(s) / h`` and ``p''(s) / h^2``). Shapes broadcast; ``h`` is (...,1)-like.
    """
    d = q1 - q0
    hv0, hv1 = h * v0, h * v1
    ha0, ha1 = h * h * a0, h * h * a1
    c3 = 10 * d - 6 * hv0 - 4 * hv1 - (3 * ha0 - ha1) / 2
    c4 = -15 * d + 8 * hv0 + 7 * hv1 + (3 * ha0 - 2 * ha1) / 2
    c5 = 6 * d - 3 * (hv0 + hv1) - (ha0 - ha1) / 2
    return np.stack([q0, hv0, ha0 / 2, c3, c4, c5], axis=-1)


def _same_rows(a: FloatArray) -> bool:
    """Whether every row of ``a`` is bit for bit its first (the last row is tried first)."""
    bits = np.ascontiguousarray(a).view(np.int64)
    return bool(np.array_equal(bits[-1], bits[0]) and np.all(bits == bits[:1]))


def _frozen(x: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    a = np.array(x, dtype=float)
    if a.shape != shape:
        raise InvalidInputError(f"trajectory {name} must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"trajectory {name} contains non-finite values")
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class Trajectory:
    """Knots of a joint trajectory: times (N,), q/dq/ddq/jerk (N, n), for ``joint_names``."""

    times: FloatArray
    q: FloatArray
    dq: FloatArray
    ddq: FloatArray
    jerk: FloatArray
    joint_names: tuple[str, ...]
    held_q: FloatArray | None = None
    label: str = ""

    def __post_init__(self) -> None:
        t = np.array(self.times, dtype=float).reshape(-1)
        n = len(self.joint_names)
        if t.size < 2:
            raise InvalidInputError("a trajectory needs at least two knots")
        if np.any(np.diff(t) <= 0.0):
            raise InvalidInputError("trajectory times must be strictly increasing")
        shape = (t.size, n)
        object.__setattr__(self, "times", _frozen(t, (t.size,), "times"))
        object.__setattr__(self, "joint_names", tuple(self.joint_names))
        for name in ("q", "dq", "ddq", "jerk"):
            object.__setattr__(self, name, _frozen(getattr(self, name), shape, name))
        if self.held_q is not None:
            h = np.array(self.held_q, dtype=float).reshape(-1)
            h.setflags(write=False)
            object.__setattr__(self, "held_q", h)

    # construction ------------------------------------------------------------------------
    @classmethod
    def from_samples(
        cls,
        times: ArrayLike,
        q: ArrayLike,
        joint_names: Sequence[str],
        *,
        dq: ArrayLike | None = None,
        ddq: ArrayLike | None = None,
        jerk: ArrayLike | None = None,
        held_q: ArrayLike | None = None,
        label: str = "",
    ) -> Trajectory:
        """Knots from samples; missing derivatives by second-order finite differences."""
        t = np.asarray(times, dtype=float).reshape(-1)
        qq = np.asarray(q, dtype=float).reshape(t.size, -1)
        v = np.gradient(qq, t, axis=0, edge_order=2) if dq is None else np.asarray(dq, float)
        a = np.gradient(v, t, axis=0, edge_order=2) if ddq is None else np.asarray(ddq, float)
        j = np.gradient(a, t, axis=0, edge_order=2) if jerk is None else np.asarray(jerk, float)
        hq = None if held_q is None else np.asarray(held_q, dtype=float)
        return cls(t, qq, v, a, j, tuple(joint_names), hq, label)

    def relabel(self, label: str) -> Trajectory:
        return Trajectory(
            self.times, self.q, self.dq, self.ddq, self.jerk, self.joint_names, self.held_q, label
        )

    # facts -------------------------------------------------------------------------------
    @property
    def n(self) -> int:
        return len(self.joint_names)

    @property
    def duration(self) -> float:
        return float(self.times[-1] - self.times[0])

    @cached_property
    def is_hold(self) -> bool:
        """Whether every knot is the first one bit for bit (q, dq, ddq and jerk): a hold, whose
        per-knot answers (torques, limits) are those of its first knot."""
        return all(_same_rows(a) for a in (self.q, self.dq, self.ddq, self.jerk))

    @cached_property
    def is_constant(self) -> bool:
        """Whether every sample of the interpolant is bit for bit its first: a hold whose
        polynomial terms past the constant are all zero (so each product with a power of ``s``
        is a zero of a fixed sign, whatever the time)."""
        return self.is_hold and not np.any(self._coefficients[..., 1:])

    def jerk_integral(self) -> float:
        """Integral over time of the squared jerk norm, trapezoidal on the knots (rad^2/s^5)."""
        return float(np.trapezoid(np.sum(self.jerk**2, axis=1), self.times))

    # interpolation -----------------------------------------------------------------------
    @cached_property
    def _coefficients(self) -> FloatArray:
        h = np.diff(self.times)[:, None]
        return quintic_hermite_coefficients(
            self.q[:-1], self.dq[:-1], self.ddq[:-1], self.q[1:], self.dq[1:], self.ddq[1:], h
        )  # (N-1, n, 6)

    def _evaluate(self, t: ArrayLike) -> tuple[FloatArray, ...]:
        tt = np.clip(np.asarray(t, dtype=float), self.times[0], self.times[-1])
        seg = np.clip(np.searchsorted(self.times, tt, side="right") - 1, 0, self.times.size - 2)
        h = (self.times[seg + 1] - self.times[seg])[..., None]
        s = ((tt - self.times[seg])[..., None]) / h
        c = self._coefficients[seg]  # (..., n, 6)
        one = np.ones_like(s)
        pw = np.stack([one, s, s**2, s**3, s**4, s**5], axis=-1)
        q = np.sum(c * pw, axis=-1)
        dq = np.sum(c[..., 1:] * pw[..., :5] * np.arange(1, 6), axis=-1) / h
        ddq = np.sum(c[..., 2:] * pw[..., :4] * np.array([2, 6, 12, 20]), axis=-1) / h**2
        jerk = np.sum(c[..., 3:] * pw[..., :3] * np.array([6, 24, 60]), axis=-1) / h**3
        return q, dq, ddq, jerk

    def sample(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(q, dq, ddq) at time(s) ``t`` (clamped to the trajectory's span)."""
        q, dq, ddq, _ = self._evaluate(t)
        return q, dq, ddq

    def resample(self, dt: float) -> Trajectory:
        """Knots every ``dt`` s (plus the end) of the interpolant, jerk from the interpolant."""
        if dt <= 0.0:
            raise InvalidInputError(f"resample step must be positive, got {dt}")
        k = max(1, int(np.ceil(self.duration / dt - 1e-9)))
        t = np.linspace(self.times[0], self.times[-1], k + 1)
        q, dq, ddq, jerk = self._evaluate(t)
        return Trajectory(t, q, dq, ddq, jerk, self.joint_names, self.held_q, self.label)

    def retimed(self, factor: float) -> Trajectory:
        """The same motion ``factor`` times slower (uniform time scaling; > 1 slows down)."""
        if factor <= 0.0:
            raise InvalidInputError(f"time scaling factor must be positive, got {factor}")
        k = float(factor)
        return Trajectory(
            self.times * k,
            self.q,
            self.dq / k,
            self.ddq / k**2,
            self.jerk / k**3,
            self.joint_names,
            self.held_q,
            self.label,
        )

    # dynamics ----------------------------------------------------------------------------
    def full_q(self, model: RobotModel) -> tuple[FloatArray, list[int]]:
        """(N, nq) configurations with the held joints filled in, and this trajectory's indices."""
        idx = [model.joint_names.index(j) for j in self.joint_names]
        base = np.zeros(model.nq) if self.held_q is None else self.held_q
        full = np.tile(base, (self.times.size, 1))
        full[:, idx] = self.q
        return full, idx

    def torques(self, model: RobotModel) -> FloatArray:
        """(N, n) RNEA torques at the knots (held joints still, payload as loaded in ``model``)."""
        if self.is_hold:  # one state throughout: one RNEA, the first knot's (as below)
            idx = [model.joint_names.index(j) for j in self.joint_names]
            q = np.zeros(model.nq) if self.held_q is None else np.array(self.held_q)
            dq, ddq = np.zeros(model.nq), np.zeros(model.nq)
            q[idx], dq[idx], ddq[idx] = self.q[0], self.dq[0], self.ddq[0]
            return np.tile(model.rnea(q, dq, ddq)[idx], (self.times.size, 1))
        full, idx = self.full_q(model)
        dq = np.zeros_like(full)
        ddq = np.zeros_like(full)
        dq[:, idx] = self.dq
        ddq[:, idx] = self.ddq
        return model.rnea_many(full, dq, ddq)[:, idx]

    # limits ------------------------------------------------------------------------------
    def check_limits(
        self,
        limits: JointLimits,
        model: RobotModel | None = None,
        *,
        kinds: Iterable[LimitKind] | None = None,
        tol: float = 1e-6,
    ) -> LimitReport:
        """The tightest knot of each limit kind; torque only when ``model`` is given.

        ``kinds`` restricts the check (default: all; a planner given no jerk limit is checked
        without JERK). ``tol`` is relative to each limit.
        """
        want = set(LimitKind) if kinds is None else set(kinds)
        lim = limits.subset(self.joint_names)
        margins: dict[LimitKind, LimitMargin] = {}
        # position: distance to the nearer bound, ratio relative to the half range
        lo, hi = self.q - lim.lower, lim.upper - self.q
        dist = np.minimum(lo, hi)
        half = np.maximum((lim.upper - lim.lower) / 2.0, 1e-12)
        i, j = np.unravel_index(int(np.argmin(dist / half)), dist.shape)
        position = LimitMargin(
            LimitKind.POSITION,
            self.joint_names[j],
            float(self.times[i]),
            float(self.q[i, j]),
            float(lim.lower[j] if lo[i, j] < hi[i, j] else lim.upper[j]),
            float(dist[i, j]),
            float(1.0 - dist[i, j] / half[j]),
        )
        if LimitKind.POSITION in want:
            margins[LimitKind.POSITION] = position
        values = {
            LimitKind.VELOCITY: self.dq,
            LimitKind.ACCELERATION: self.ddq,
            LimitKind.JERK: self.jerk,
        }
        if model is not None and LimitKind.TORQUE in want:
            values[LimitKind.TORQUE] = self.torques(model)
        for kind, val in values.items():
            if kind not in want:
                continue
            bound = lim.bound(kind)
            ratio = np.abs(val) / bound
            i, j = np.unravel_index(int(np.argmax(ratio)), ratio.shape)
            margins[kind] = LimitMargin(
                kind,
                self.joint_names[j],
                float(self.times[i]),
                float(val[i, j]),
                float(bound[j]),
                float(bound[j] - abs(val[i, j])),
                float(ratio[i, j]),
            )
        return LimitReport(margins, tol, tuple(margins))

    # plotting ----------------------------------------------------------------------------
    def plot(
        self, path: str | Path, model: RobotModel | None = None, title: str = "", dpi: int = 80
    ) -> Path:
        """Write a PNG with q, dq, ddq, jerk (and RNEA torque given ``model``) per joint."""
        from yori._optional import require

        mpl = require("matplotlib")
        mpl.use("Agg")
        plt = require("matplotlib.pyplot")
        rows = [("q [rad]", self.q), ("dq [rad/s]", self.dq), ("ddq [rad/s²]", self.ddq)]
        rows.append(("jerk [rad/s³]", self.jerk))
        if model is not None:
            rows.append(("torque [N m]", self.torques(model)))
        fig, axes = plt.subplots(len(rows), 1, figsize=(7.0, 1.7 * len(rows)), sharex=True)
        for ax, (name, data) in zip(axes, rows, strict=True):
            for k, joint in enumerate(self.joint_names):
                ax.plot(self.times, data[:, k], label=joint, lw=1.2)
            ax.set_ylabel(name, fontsize=8)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=6, ncol=3, loc="best")
        axes[-1].set_xlabel("t [s]")
        fig.suptitle(title or self.label or "trajectory", fontsize=10)
        fig.tight_layout()
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(out, dpi=dpi)
        plt.close(fig)
        return out


def concatenate(parts: Sequence[Trajectory], label: str = "") -> Trajectory:
    """Join trajectories end to start (times shifted); a shared knot is kept once."""
    if not parts:
        raise InvalidInputError("concatenate needs at least one trajectory")
    names = parts[0].joint_names
    if any(p.joint_names != names for p in parts):
        raise InvalidInputError("concatenated trajectories must have the same joints")
    cols: list[list[FloatArray]] = [[], [], [], [], []]
    offset = 0.0
    for k, p in enumerate(parts):
        sl = slice(0, None) if k == 0 else slice(1, None)
        if k > 0 and not np.allclose(p.q[0], parts[k - 1].q[-1], atol=1e-9):
            raise InvalidInputError(f"trajectory {k} does not start where {k - 1} ends")
        for c, arr in zip(
            cols, (p.times - p.times[0] + offset, p.q, p.dq, p.ddq, p.jerk), strict=True
        ):
            c.append(arr[sl])
        offset += p.duration
    t, q, dq, ddq, jerk = (np.concatenate(c) for c in cols)
    return Trajectory(t, q, dq, ddq, jerk, names, parts[0].held_q, label or parts[0].label)
