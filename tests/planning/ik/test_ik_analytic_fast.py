"""The plain-float analytic IK gives, bit for bit, what the straightforward derivation gives.

``_reference`` below is the solver as first written (numpy mirror, one helper call per branch and
per joint, dataclass constructors): same branches, same order, same limit flags and the same
bits of every joint value on seeded random poses, singular and stretched ones, custom limits,
both conventions and axis-aligned poses with signed zeros (where ``atan2`` tells -0.0 from 0.0).
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest

from yori.planning.ik.analytic import AnalyticSolution, Convention, IKBranch, solve_analytic
from yori.planning.ik.analytic_branches import SINGULAR_SCAN, Raw
from yori.planning.ik.limits import JOINT_NAMES, chain_indices, default_limits
from yori.robot.dh import A1, A3, A4, D3, D5, MODEL_TO_DH, THETA_OFFSET, fk_dh, mirror_pose

TWO_PI = 2.0 * math.pi
_SCAN = np.radians(np.concatenate([[0.0], np.repeat(np.arange(1, 181), 2)]))
_SCAN[2::2] *= -1.0


def _clip(x: float, tol: float) -> float | None:
    return None if abs(x) > 1.0 + tol else max(-1.0, min(1.0, x))


def _position(
    p: list[float], sigma: int, psi: float, t6: float, phi: float, singular: bool, tol: float
) -> list[Raw]:
    cphi, sphi = math.cos(phi), math.sin(phi)
    pv, pu = -sphi * p[0] + cphi * p[1], cphi * p[0] + sphi * p[1]
    k = _clip((D3 + D5 - pv) / A1, tol)
    if k is None:
        return []
    a, sols = math.asin(k), list[Raw]()
    for tt2 in (a, math.pi - a):
        X, Z = pu - A1 * math.cos(tt2), -p[2]
        c4 = _clip((X * X + Z * Z - A3 * A3 - A4 * A4) / (2.0 * A3 * A4), tol)
        if c4 is None:
            continue
        for elbow in (1, -1):
            t4 = elbow * math.acos(c4)
            t3 = math.atan2(Z, X) - math.atan2(A4 * math.sin(t4), A3 + A4 * c4)
            t2 = tt2 + THETA_OFFSET
            th = (phi - t2, t2, t3, t4, psi - t3 - t4, t6)
            sols.append((th, sigma, 1 if math.cos(tt2) >= 0 else -1, elbow, singular))
    return sols


def _phi(R: list[list[float]], t6: float) -> float:
    s6, c6 = math.sin(t6), math.cos(t6)
    return math.atan2(s6 * R[0][0] + c6 * R[0][1], -(s6 * R[1][0] + c6 * R[1][1]))


def _raw(T: np.ndarray, tol: float, singular_t6: float) -> list[Raw]:
    R, p = T[:3, :3].tolist(), T[:3, 3].tolist()
    r31, r32, r33 = R[2]
    rho = math.hypot(r31, r32)
    if rho < 1e-9:
        for delta in _SCAN:
            t6 = singular_t6 + float(delta)
            sols = _position(p, 1, math.atan2(-r33, rho), t6, _phi(R, t6), True, tol)
            if sols:
                return sols
        return []
    sols = []
    for sigma in (1, -1):
        t6 = math.atan2(-sigma * r32, sigma * r31)
        psi = math.atan2(-r33, sigma * rho)
        sols += _position(p, sigma, psi, t6, _phi(R, t6), False, tol)
    return sols


def _into(x: float, a: float, b: float) -> float:
    x = (x + math.pi) % TWO_PI - math.pi
    for shift in (0.0, TWO_PI, -TWO_PI):
        if a - 1e-12 <= x + shift <= b + 1e-12:
            return x + shift
    return x


def _reference(
    arm: str,
    T: np.ndarray,
    convention: Convention = "model",
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    singular_t6: float = 0.0,
) -> list[IKBranch]:
    """The solver as first written: a list of ``IKBranch``."""
    dlo, dhi = default_limits().chain(arm)
    lo = (dlo if lower is None else np.asarray(lower, dtype=float)).tolist()
    hi = (dhi if upper is None else np.asarray(upper, dtype=float)).tolist()
    off = MODEL_TO_DH.tolist()
    raw = _raw(mirror_pose(T) if arm == "right" else np.asarray(T), 1e-10, singular_t6)
    names = [JOINT_NAMES[i] for i in chain_indices(arm)]
    out: list[IKBranch] = []
    seen: list[list[float]] = []
    for th, sigma, shoulder, elbow, singular in raw:
        t = [float(x) for x in th]
        if arm == "right":
            t[0] = -t[0]
        qm = [_into(x - o, a, b) for x, o, a, b in zip(t, off, lo, hi, strict=True)]
        if any(
            all(
                abs((x - y + math.pi) % TWO_PI - math.pi) < 1e-9 for x, y in zip(qm, s, strict=True)
            )
            for s in seen
        ):
            continue
        seen.append(qm)
        bad = [i for i, x in enumerate(qm) if x < lo[i] - 1e-12 or x > hi[i] + 1e-12]
        q = np.array(qm if convention == "model" else [x + o for x, o in zip(qm, off, strict=True)])
        viol = tuple(names[i] for i in bad)
        out.append(IKBranch(q, convention, not bad, viol, sigma, shoulder, elbow, singular))
    return out


def _assert_same(got: AnalyticSolution, want: list[IKBranch]) -> None:
    assert len(got.branches) == len(want)
    for g, w in zip(got.branches, want, strict=True):
        assert g.q.tobytes() == w.q.tobytes(), (g.q, w.q)  # bit for bit
        for f in ("convention", "within_limits", "violations", "wrist", "shoulder", "elbow"):
            assert getattr(g, f) == getattr(w, f), f
        assert g.singular == w.singular


def _poses(arm: str, n: int, seed: int) -> list[tuple[np.ndarray, np.ndarray, bool]]:
    """Random poses; every 7th wrist-singular, every 11th stretched, every 13th on a
    quarter-turn grid (exact zeros), every 17th out of reach, every 19th rounded (then no
    longer a rigid transform: ``False``)."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        th = rng.uniform(-math.pi, math.pi, 6)
        if k % 7 == 0:
            th[4] = math.pi / 2 - th[2] - th[3]
        if k % 11 == 0:
            th[3] = 0.0
        if k % 13 == 0:
            th = np.round(th / (math.pi / 2)) * (math.pi / 2)
        T = fk_dh(arm, th)
        if k % 17 == 0:
            T[:3, 3] *= 1.5
        if k % 19 == 0:
            T = np.round(T, 1)
        out.append((T, th, k % 19 != 0))
    return out


@pytest.mark.parametrize("arm", ["left", "right"])
def test_fast_solver_equals_the_reference_bit_for_bit(arm: str) -> None:
    lo, hi = default_limits().chain(arm)
    counts = []
    for T, th, rigid in _poses(arm, 1000, 11 + (arm == "right")):
        for kw in (
            {},
            {"convention": "dh"},
            {"singular_t6": th[5]},
            {"lower": 0.5 * lo, "upper": 0.5 * hi},
        ):
            sol = solve_analytic(arm, T, **kw)  # type: ignore[arg-type]
            _assert_same(sol, _reference(arm, T, **kw))
            counts.append(len(sol))
            for b in sol if rigid else ():  # and the branches are solutions
                theta = b.q + (MODEL_TO_DH if b.convention == "model" else 0.0)
                np.testing.assert_allclose(fk_dh(arm, theta), T, atol=1e-9, rtol=0)
    assert min(counts) == 0 and max(counts) == 8  # unreachable poses and 8-branch ones both met


@pytest.mark.parametrize("arm", ["left", "right"])
def test_axis_aligned_poses_with_signed_zeros(arm: str) -> None:
    """The right arm's entry-by-entry mirror gives the zeros' signs the matrix product gives."""
    rng = np.random.default_rng(4)
    n = reached = 0
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            R = np.zeros((3, 3))
            R[range(3), perm] = signs
            if np.linalg.det(R) < 0:
                continue
            for _ in range(4):
                Rz = R.copy()
                Rz[R == 0] = np.where(rng.random(6) < 0.5, 0.0, -0.0)
                for p in ([0.6, 0.3, -0.2], [0.5, -0.0, 0.0], [0.7, -0.25, -0.3]):
                    T = np.eye(4)
                    T[:3, :3], T[:3, 3] = Rz, p
                    sol = solve_analytic(arm, T)
                    _assert_same(sol, _reference(arm, T))
                    n += 1
                    reached += sol.reachable
    assert n == 24 * 4 * 3 and reached > 100


def test_singular_scan_and_fast_branch_objects() -> None:
    np.testing.assert_array_equal(np.array(SINGULAR_SCAN), _SCAN)
    T = fk_dh("left", np.array([0.3, -0.2, 0.9, 0.4, -0.5, 1.0]))
    sol = solve_analytic("left", T)
    b = sol.branches[0]
    rebuilt = IKBranch(**{f.name: getattr(b, f.name) for f in dataclasses.fields(IKBranch)})
    assert repr(rebuilt) == repr(b)
    assert dataclasses.replace(b, elbow=-b.elbow).elbow == -b.elbow
    with pytest.raises(dataclasses.FrozenInstanceError):
        b.elbow = 0  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        sol.reason = "x"  # type: ignore[misc]
    assert repr(AnalyticSolution(sol.arm, sol.branches, sol.reason)) == repr(sol)
    assert sol == AnalyticSolution(sol.arm, sol.branches, sol.reason)
