"""A synthetic, deterministic run written with RunLog: the fixture most telemetry tests read.

The motion is q(t) = q_mid + A sin(w t + phi) on every joint (A a third of the half-range, so
within limits), dq and ddq analytic, tau = RNEA(q, dq, ddq) of the real robot model, tool poses
from its forward kinematics. Three steps: ``fetch`` (left, succeeds), ``flip`` (right, fails
once, is retried and succeeds), ``serve`` (both arms, cancelled).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from yori.hardware.backend import BackendFault, JointCommand, JointState
from yori.robot.description import RobotDescription
from yori.robot.model import RobotModel
from yori.telemetry import RunLog

START_NS = 1_765_000_000_123_456_789
DT = 1e-3
TICKS = 1500  # 1.5 s at 1 kHz
STEPS = (  # id, name, arms, start tick, end tick, outcome
    ("s1", "fetch", ("left",), 0, 500, "step_succeeded"),
    ("s2", "flip", ("right",), 500, 1000, "step_succeeded"),
    ("s3", "serve", ("left", "right"), 1000, 1499, "step_cancelled"),
)
FAULT_TICK = 700
RETRY_TICK = 750


@dataclass(frozen=True)
class Motion:
    """The deterministic joint motion (vectorised over t)."""

    mid: np.ndarray
    amp: np.ndarray
    w: np.ndarray
    phi: np.ndarray

    def state(self, t: float, model: RobotModel) -> tuple[JointState, np.ndarray]:
        s = np.sin(self.w * t + self.phi)
        c = np.cos(self.w * t + self.phi)
        q = self.mid + self.amp * s
        dq = self.amp * self.w * c
        ddq = -self.amp * self.w**2 * s
        tau = model.rnea(q, dq, ddq)
        temp = 30.0 + 0.5 * np.arange(q.size) + t
        return JointState(t=t, q=q, dq=dq, tau=tau, temperature=temp), ddq


def make_motion(description: RobotDescription) -> Motion:
    lo, hi = description.lower, description.upper
    n = lo.size
    return Motion(
        mid=(lo + hi) / 2,
        amp=(hi - lo) / 6,
        w=np.linspace(1.5, 4.0, n),
        phi=np.linspace(0.0, 2.0, n),
    )


@dataclass(frozen=True)
class SyntheticRun:
    path: Path
    motion: Motion
    states: tuple[JointState, ...]
    commands: tuple[JointCommand, ...]
    plan: dict[str, object]
    report: dict[str, object]


Perturb = Callable[[int, JointState], JointState]


def write_run(
    path: Path,
    description: RobotDescription,
    model: RobotModel,
    perturb: Perturb | None = None,
    **kwargs: object,
) -> SyntheticRun:
    motion = make_motion(description)
    n = len(description.joint_names)
    kp, kd = np.full(n, 80.0), np.full(n, 3.0)
    plan = {"recipe": "synthetic", "steps": [{"id": s[0], "skill": s[1]} for s in STEPS]}
    report = {"status": "cancelled", "steps": {s[0]: s[5] for s in STEPS}}
    states, commands = [], []
    starts = {s[3]: s for s in STEPS}
    ends = {s[4]: s for s in STEPS}
    with RunLog(path, description.joint_names, start_ns=START_NS, **kwargs) as log:  # type: ignore[arg-type]
        log.metadata(recipe="recipes/synthetic.yaml", backend="sim", git_sha="0" * 40)
        log.plan(plan, t=0.0)
        log.event("run_started", 0.0, message="synthetic")
        for k in range(TICKS):
            t = k * DT
            if k in starts:
                sid, name, arms, *_ = starts[k]
                log.event(
                    "step_started",
                    t,
                    step_id=sid,
                    step_name=name,
                    arms=arms,
                    source=f"recipes/synthetic.yaml:{3 + k // 100}:5",
                )
            state, _ = motion.state(t, model)
            if perturb is not None:
                state = perturb(k, state)
            cmd = JointCommand(tau_ff=state.tau, q=state.q, dq=state.dq, kp=kp, kd=kd)
            log.joint_state(state)
            log.joint_command(t, cmd, applied=cmd.effort(state.q, state.dq))
            states.append(state)
            commands.append(cmd)
            for arm in ("left", "right"):
                log.tool_pose(arm, t, model.fk(state.q, f"{arm}_tcp"))
            T = np.eye(4)
            T[:3, 3] = (0.5, 0.1 * np.sin(t), 0.9)
            log.object_pose("fry_basket", t, T)
            if k % 100 == 0:
                log.appliance(
                    t, "deep_fryer", "deep_fryer", {"temperature": 300.0 + t, "heating": True}
                )
            if k == FAULT_TICK:
                log.fault(
                    t,
                    BackendFault(
                        "right_elbow", "winding over temperature", "overheat", {"temperature": 81.5}
                    ),
                )
                log.event(
                    "step_failed",
                    t,
                    step_id="s2",
                    step_name="flip",
                    arms=("right",),
                    message="fault on right_elbow",
                )
            if k == RETRY_TICK:
                log.event("retry", t, step_id="s2", message="attempt 2 of 3")
                log.event("step_started", t, step_id="s2", step_name="flip", arms=("right",))
            if k in ends:
                sid, name, arms, *_, kind = ends[k]
                log.event(
                    kind,
                    t,
                    step_id=sid,
                    step_name=name,
                    arms=arms,
                    message="" if kind == "step_succeeded" else "cancelled by the user",
                )
        t_end = (TICKS - 1) * DT
        log.event("safe_stop", t_end, arms=("left", "right"), message="cancelled")
        log.report(report, t=t_end)
        log.event("run_finished", t_end, details={"status": "cancelled"})
    return SyntheticRun(path, motion, tuple(states), tuple(commands), plan, report)
