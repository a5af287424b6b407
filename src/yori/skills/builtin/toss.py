"""``toss``: compliant periodic motion of a held basket or pan (seed 3.2, seasoning fries).

The tool point oscillates ``amplitude * sin(2 pi f t)`` along a tool-frame axis under a
raised-cosine envelope (one period in, one out) so the motion starts and ends at rest. The joint
motion is the linearised map ``dq = J^+ dx`` at the start pose (cm amplitudes), so the dynamic
check sees exactly the joint velocities, accelerations and torques the wrist must deliver. A
short stiff hold at the start pose ends it: the soft arm sags under its load while it tosses,
and the next step starts from where the plan has it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from yori.planning.trajectory import Trajectory
from yori.skills.base import ControlMode, Segment, Skill, SkillPlan
from yori.skills.context import PlanContext
from yori.skills.params.toss import TossParams
from yori.skills.primitives import hold, payloads

__all__ = ["Toss", "toss_profile"]

_STIFFNESS = {"soft": 250.0, "medium": 800.0}
SETTLE_S = 0.5
"""Stiff hold (s) at the start pose after the toss: the arm comes back from its compliant sag."""


def toss_profile(
    amplitude: float, frequency: float, cycles: int, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """Times and displacement of the enveloped sine (``cycles`` periods plus ramps)."""
    period = 1.0 / frequency
    total = (cycles + 2) * period
    t = np.arange(0.0, total + dt / 2, dt)
    env = np.ones_like(t)
    ramp_in, ramp_out = t < period, t > total - period
    env[ramp_in] = 0.5 - 0.5 * np.cos(np.pi * t[ramp_in] / period)
    env[ramp_out] = 0.5 - 0.5 * np.cos(np.pi * (total - t[ramp_out]) / period)
    return t, amplitude * env**2 * np.sin(2 * np.pi * frequency * t)


class Toss(Skill):
    name = "toss"
    params: TossParams

    def plan(self, ctx: PlanContext, q_start: np.ndarray) -> SkillPlan:
        p = self.params
        ctx.state = ctx.state.with_q(q_start.copy())
        idx = ctx.planner.owned(p.arm, ctx.with_waist)
        frame = f"{p.arm}_tcp"
        T = ctx.robot.fk(q_start, frame)
        direction = T[:3, "xyz".index(p.axis)]
        J = ctx.robot.jacobian(q_start, frame)[:, idx]
        # keep orientation: map a pure translation twist
        twist = np.concatenate([direction, np.zeros(3)])
        dq_per_m = np.linalg.pinv(J, rcond=1e-4) @ twist
        dt = min(0.005, 1.0 / (50.0 * p.frequency))
        t, x = toss_profile(p.amplitude, p.frequency, p.cycles, dt)
        q = np.tile(q_start, (t.size, 1))
        q[:, idx] += np.outer(x, dq_per_m)
        v = np.gradient(x, t, edge_order=2)
        a = np.gradient(v, t, edge_order=2)
        j = np.gradient(a, t, edge_order=2)
        dq, ddq, jerk = (np.zeros_like(q) for _ in range(3))
        dq[:, idx], ddq[:, idx], jerk[:, idx] = (
            np.outer(v, dq_per_m),
            np.outer(a, dq_per_m),
            np.outer(j, dq_per_m),
        )
        traj = Trajectory(t, q, dq, ddq, jerk, ctx.robot.joint_names, label="toss")
        stiffness = p.stiffness if isinstance(p.stiffness, float) else _STIFFNESS[p.stiffness]
        seg = Segment(
            label=f"toss {p.object} {p.cycles}x at {p.frequency:g} Hz",
            duration=float(t[-1]),
            trajectory=traj,
            modes={
                p.arm: ControlMode.mpc(traj)
                if p.controller == "mpc"
                else ControlMode.compliant(stiffness)
            },
            payloads=payloads(ctx),
        )
        settle = replace(
            hold(ctx, (p.arm,), SETTLE_S, f"settle {p.object}"),
            modes={p.arm: ControlMode.stiff()},
        )
        return SkillPlan((seg, settle), q_start.copy(), {"peak_speed_m_s": float(np.abs(v).max())})
