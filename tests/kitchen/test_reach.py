"""Every named frame of the default cell is reachable by at least one arm, with margin.

Two checks: the distance envelope of :mod:`yori.kitchen.reach` (no solver), and the analytic
IK of :mod:`yori.planning.ik` with the tool axis along the frame's approach direction, joint
limits shrunk by :data:`JOINT_MARGIN`, at the frame and at the pre-approach point
:data:`APPROACH_BACKOFF` back along the approach (where a move toward the frame starts).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from yori.kitchen import Frame, KitchenLayout
from yori.kitchen.reach import MAX_REACH, TCP_OFFSET, reach, shoulder_centre
from yori.robot.dh import fk_dh, model_to_dh

JOINT_MARGIN = 0.05  # rad kept from every joint limit
APPROACH_BACKOFF = 0.05  # m
REACH_MARGIN = 0.05  # m inside the distance envelope


def test_shoulder_centre_matches_the_dh_chain() -> None:
    # the shoulder centre is the origin of DH frame 2 for any waist angle (right = mirror)
    from yori.robot.dh import fk_chain

    for w in (-1.0, 0.0, 0.7):
        theta = np.array([w, 0.3, 0.0, 0.0, 0.0, 0.0])
        p = fk_chain(theta, upto=2)[:3, 3]
        assert shoulder_centre("left", w) == pytest.approx(p)
        assert shoulder_centre("right", -w) == pytest.approx(p * [1.0, -1.0, 1.0])


def test_envelope_radius_bounds_the_real_arm() -> None:
    rng = np.random.default_rng(0)
    farthest = 0.0
    for _ in range(2000):
        q = rng.uniform(-2.5, 2.5, 6)
        for arm in ("left", "right"):
            ee = fk_dh(arm, model_to_dh(q))[:3, 3]
            d = float(np.linalg.norm(ee - shoulder_centre(arm, q[0])))
            assert d <= MAX_REACH + 1e-9
            farthest = max(farthest, d)
    assert farthest > MAX_REACH - 0.01  # the bound is tight


def test_every_frame_inside_the_reach_envelope(layout: KitchenLayout) -> None:
    for frame in layout.frames().values():
        r = reach(layout, frame)
        assert r.margin > REACH_MARGIN, r


def _ee_targets(layout: KitchenLayout, frame: Frame, backoff: float) -> list[np.ndarray]:
    """Wrist-centre poses (body frame) putting the tcp on the frame, tool axis = approach,
    for a few rolls about the tool axis (the wrist roll absorbs the rest)."""
    base = np.eye(4)
    base[:3, 3] = layout.robot.position
    c, s = math.cos(layout.robot.yaw), math.sin(layout.robot.yaw)
    base[:2, :2] = [[c, -s], [s, c]]
    T = np.linalg.inv(base) @ frame.matrix()
    T[:3, 3] -= (TCP_OFFSET + backoff) * T[:3, 2]
    out = []
    for roll in (0.0, math.pi / 2, math.pi, -math.pi / 2):
        Rz = np.eye(4)
        Rz[:2, :2] = [[math.cos(roll), -math.sin(roll)], [math.sin(roll), math.cos(roll)]]
        out.append(T @ Rz)
    return out


def _ik_margin(layout: KitchenLayout, frame: Frame, backoff: float) -> tuple[str, float]:
    from yori.planning.ik.analytic import chain_limits, solve_analytic

    best = ("none", -math.inf)
    for arm in ("left", "right"):
        lo, hi = chain_limits(arm, None, None)
        for T in _ee_targets(layout, frame, backoff):
            sol = solve_analytic(arm, T, "model", lower=lo + JOINT_MARGIN, upper=hi - JOINT_MARGIN)
            for b in sol.feasible:
                q = b.q_model()
                margin = float(min(np.min(q - lo), np.min(hi - q)))
                # FK(IK) reproduces the target: the solver is what we think it is
                assert fk_dh(arm, model_to_dh(q)) == pytest.approx(T, abs=1e-8)
                if margin > best[1]:
                    best = (arm, margin)
    return best


def test_every_frame_reachable_by_ik_with_margin(layout: KitchenLayout) -> None:
    """Every frame a tool arrives at with its orientation (slots, mounts, tools, drops,
    outlets) in full pose; ``work`` waypoints for held loads are reached with the orientation
    relaxed (5-DoF arm, waist fixed) and are checked in context by the kinematic level."""
    from yori.kitchen.specs import FrameKind

    pytest.importorskip("yori.planning.ik.analytic")
    failures = []
    for frame in layout.frames().values():
        if frame.kind is FrameKind.WORK:
            continue
        for backoff in (0.0, APPROACH_BACKOFF):
            arm, margin = _ik_margin(layout, frame, backoff)
            if margin < JOINT_MARGIN:
                failures.append((frame.name, backoff, arm, margin))
    assert not failures, failures
