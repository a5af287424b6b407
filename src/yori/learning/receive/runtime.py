"""Running a learned receive policy: the runner interface, the rollout, the arm's alignment.

A runner (:class:`DiffusionRunner`, :class:`LPTRunner`) answers :meth:`act` once per policy
step (:data:`~yori.learning.receive.episodes.POLICY_DT`) with the pitch joints' next change,
replanning at its own rate (diffusion: a new chunk every ``EXEC_STEPS`` steps; LPT: a few
Langevin steps on the plan and one action every step). :func:`rollout` runs a runner in closed
loop against a box state source (the predicted flight at planning time) and the commanded
joint state, and reports where and when the tool point comes within the latch distance of the
box. :func:`align` turns the robot so that the catching arm's plane contains the box's flight
(the seed's three-pitch-joint simplification needs the throw in the arm's plane).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from yori._optional import require
from yori.learning.receive.episodes import ACT_DIM, POLICY_DT, observation
from yori.learning.receive.retarget import ArmPlane
from yori.learning.receive.weights_io import LoadedPolicy
from yori.robot.model import RobotModel

__all__ = [
    "DiffusionRunner",
    "LPTRunner",
    "MotionLimits",
    "Rollout",
    "align",
    "make_runner",
    "rollout",
]

FloatArray = NDArray[np.float64]
BoxState = Callable[[float], tuple[FloatArray, FloatArray]]


class DiffusionRunner:
    """Diffusion policy at run time: DDIM chunks, ``EXEC_STEPS`` actions each."""

    def __init__(self, policy: LoadedPolicy, seed: int = 0) -> None:
        self.p = policy
        self.seed = seed
        self.reset()

    def reset(self) -> None:
        torch = require("torch")
        self.gen = torch.Generator().manual_seed(self.seed)
        self.history: list[FloatArray] = []
        self.queue: list[FloatArray] = []

    def act(self, obs: FloatArray) -> FloatArray:
        from yori.learning.receive.diffusion import EXEC_STEPS, OBS_STEPS, sample_chunk

        torch = require("torch")
        self.history.append(self.p.norm.obs(obs))
        if not self.queue:
            win = [
                self.history[max(len(self.history) - OBS_STEPS + i, 0)] for i in range(OBS_STEPS)
            ]
            o = torch.tensor(np.array(win)[None], dtype=torch.float32)
            chunk = sample_chunk(self.p.model, o, self.gen)[0].numpy().astype(float)
            self.queue = [self.p.norm.unact(a) for a in chunk[:EXEC_STEPS]]
        return self.queue.pop(0)


class LPTRunner:
    """Latent Plan Transformer at run time: replan z0 (Langevin), then one action."""

    def __init__(
        self,
        policy: LoadedPolicy,
        seed: int = 0,
        replan_steps: int = 2,
        plan_steps: int = 20,
        step_size: float = 0.05,
    ) -> None:
        self.p = policy
        self.seed = seed
        self.replan_steps, self.plan_steps, self.step_size = replan_steps, plan_steps, step_size
        # the Langevin steps need the gradient with respect to z0 only: without the weights'
        # gradients a replan costs ~12 % less
        policy.model.requires_grad_(False)
        self.reset()

    def reset(self) -> None:
        torch = require("torch")
        from yori.learning.receive.lpt import LATENT

        self.gen = torch.Generator().manual_seed(self.seed)
        self.obs: list[FloatArray] = []
        self.act_hist: list[FloatArray] = []
        self.z0 = torch.zeros((1, LATENT))
        self.y = torch.tensor([float(self.p.norm.ret(self.p.target_return))])

    def act(self, obs: FloatArray) -> FloatArray:
        from yori.learning.receive.lpt import CONTEXT, langevin

        torch = require("torch")
        self.obs.append(self.p.norm.obs(obs))
        o = np.array(self.obs[-CONTEXT:])
        known = self.act_hist[-(len(o) - 1) :] if len(o) > 1 else []
        a = np.vstack([*known, np.zeros(ACT_DIM)]) if known else np.zeros((1, ACT_DIM))
        m = np.ones(len(o))
        m[-1] = 0.0  # the action to come is not known yet
        ot = torch.tensor(o[None], dtype=torch.float32)
        at = torch.tensor(a[None], dtype=torch.float32)
        mt = torch.tensor(m[None], dtype=torch.float32)
        steps = self.plan_steps if len(self.obs) == 1 else self.replan_steps
        self.z0 = langevin(
            self.p.model, self.z0, ot, at, mt, self.y, steps, self.step_size, self.gen, noise=False
        )
        with torch.no_grad():
            mean = self.p.model(self.z0, ot)[0, -1].numpy().astype(float)
        self.act_hist.append(mean)
        return self.p.norm.unact(mean)


def make_runner(policy: LoadedPolicy, seed: int = 0) -> DiffusionRunner | LPTRunner:
    return DiffusionRunner(policy, seed) if policy.kind == "diffusion" else LPTRunner(policy, seed)


@dataclass(frozen=True)
class Rollout:
    """Policy-rate knots of the pitch joints and the predicted catch."""

    times: FloatArray
    q: FloatArray
    dq: FloatArray
    ddq: FloatArray
    jerk: FloatArray
    """Constant over each step (the knots are a piecewise-cubic motion)."""
    latch: float | None
    """When the tool point first comes within the latch distance of the box, s."""
    closest: float
    act_seconds: FloatArray
    """Wall time of each :meth:`act` call, s."""


@dataclass(frozen=True)
class MotionLimits:
    """Per-joint velocity, acceleration and jerk bounds of the pitch joints."""

    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray


def _step(
    q: FloatArray, v: FloatArray, a: FloatArray, target: FloatArray, lim: MotionLimits, dt: float
) -> FloatArray:
    """The jerk (constant over ``dt``) that heads for ``target`` within the limits."""
    v_want = (target - q) / dt
    j = np.clip(((v_want - v) / dt - a) / dt, -lim.jerk, lim.jerk)
    j = np.clip(j, (-lim.acceleration - a) / dt, (lim.acceleration - a) / dt)
    j = np.clip(
        j, (-lim.velocity - v - a * dt) / (dt * dt / 2), (lim.velocity - v - a * dt) / (dt * dt / 2)
    )
    return np.asarray(np.clip(j, -lim.jerk, lim.jerk), dtype=float)


def rollout(
    runner: Any,
    plane: ArmPlane,
    box: BoxState,
    q0: FloatArray,
    duration: float,
    capture: float,
    lower: FloatArray,
    upper: FloatArray,
    limits: MotionLimits | None = None,
) -> Rollout:
    """Closed-loop rollout (module docstring); the box is in the hand from the latch on. Each
    action is a position target for the next step; with ``limits`` the joints move towards it
    with a jerk constant over the step and clipped to the jerk, acceleration and velocity
    bounds (the knots are then a piecewise-cubic motion inside them), else straight there."""
    import time

    runner.reset()
    dt = POLICY_DT
    n = int(np.ceil(duration / dt))
    q, v, acc = [np.asarray(q0, dtype=float)], [np.zeros(ACT_DIM)], [np.zeros(ACT_DIM)]
    jerks = []
    latch: float | None = None
    closest = np.inf
    walls = []
    for k in range(n):
        t = k * dt
        b, bv = _seen_box(plane, box, q, t, latch, dt)
        w0 = time.perf_counter()
        dq_seen = (q[-1] - q[-2]) / dt if len(q) > 1 else np.zeros(ACT_DIM)
        step = runner.act(observation(b, bv, q[-1], dq_seen))
        walls.append(time.perf_counter() - w0)
        target = np.clip(q[-1] + step, lower, upper)
        j, q_next, v_next, a_next = _advance(q[-1], v[-1], acc[-1], target, limits, dt)
        if latch is None:
            latch, near = _latch_in_step(
                plane, box, (q[-1], v[-1], acc[-1], j), q_next, limits is None, t, dt, capture
            )
            closest = min(closest, near)
        q.append(q_next)
        v.append(v_next)
        acc.append(a_next)
        jerks.append(j)
    jerks.append(np.zeros(ACT_DIM))
    times = np.arange(n + 1) * dt
    return Rollout(
        times,
        np.array(q),
        np.array(v),
        np.array(acc),
        np.array(jerks),
        latch,
        closest,
        np.array(walls),
    )


def _seen_box(
    plane: ArmPlane, box: BoxState, q: list[FloatArray], t: float, latch: float | None, dt: float
) -> tuple[FloatArray, FloatArray]:
    """The box's position and velocity the policy observes at ``t``: the predicted flight, or
    from the latch on the hand's (the box is in it)."""
    if latch is None:
        return box(t)
    tcp = plane.fk(q[-1])[2]
    bv = (tcp - plane.fk(q[-2])[2]) / dt if len(q) > 1 else np.zeros(2)
    return tcp, bv


def _advance(
    q: FloatArray,
    v: FloatArray,
    a: FloatArray,
    target: FloatArray,
    limits: MotionLimits | None,
    dt: float,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """One step towards ``target``: (jerk, position, velocity, acceleration) after it, within
    ``limits`` (None: straight there)."""
    if limits is None:
        return np.zeros(ACT_DIM), target, (target - q) / dt, np.zeros(ACT_DIM)
    j = _step(q, v, a, target, limits, dt)
    a_next = a + j * dt
    v_next = v + a * dt + j * dt * dt / 2
    q_next = q + v * dt + a * dt * dt / 2 + j * dt**3 / 6
    return j, q_next, v_next, a_next


def _latch_in_step(
    plane: ArmPlane,
    box: BoxState,
    state: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    q_next: FloatArray,
    straight: bool,
    t: float,
    dt: float,
    capture: float,
) -> tuple[float | None, float]:
    """When within the step from ``t`` (ten samples of it; ``state``: position, velocity,
    acceleration and jerk at its start, ``straight``: a straight move to ``q_next``) the hand
    first comes within ``capture`` of the box, or None; and the closest it came."""
    q, v, a, j = state
    closest = np.inf
    for s in np.linspace(0.0, 1.0, 11)[1:]:
        h = s * dt
        qs = q + v * h + a * h * h / 2 + j * h**3 / 6
        if straight:
            qs = q + s * (q_next - q)
        d = float(np.linalg.norm(plane.fk(qs)[2] - box(t + h)[0]))
        closest = min(closest, d)
        if d < capture:
            return t + h, closest
    return None, closest


def align(
    robot: RobotModel,
    arm: str,
    q: FloatArray,
    point: FloatArray,
    direction: FloatArray,
    with_waist: bool,
    lower: FloatArray,
    upper: FloatArray,
) -> tuple[FloatArray, float]:
    """Waist and shoulder yaw putting ``point`` (body frame) in the arm's plane with the plane's
    u axis against the horizontal ``direction`` the box flies in; (configuration, residual m)."""
    from scipy.optimize import least_squares

    names = robot.joint_names
    iw, iy = names.index("waist"), names.index(f"{arm}_shoulder_yaw")
    d = np.array([direction[0], direction[1], 0.0])
    d /= max(float(np.linalg.norm(d)), 1e-9)

    def config(x: FloatArray) -> FloatArray:
        out = np.asarray(q, dtype=float).copy()
        if with_waist:
            out[iw] = x[0]
        out[iy] = x[-1]
        return out

    def residual(x: FloatArray) -> list[float]:
        p = ArmPlane.of(robot, arm, config(x))
        r = [float(p.u_axis @ -d) - 1.0] if with_waist else []
        return [*r, float(p.off_plane(point))]

    idx = [iw, iy] if with_waist else [iy]
    x0 = np.array([q[i] for i in idx], dtype=float)
    sol = least_squares(residual, x0, bounds=(lower[idx], upper[idx]))
    qa = config(sol.x)
    return qa, float(ArmPlane.of(robot, arm, qa).off_plane(point))
