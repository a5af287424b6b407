"""A human-like receiving model: synthetic demonstrations in the seed's layout (seed 5.2.1).

The seed filmed 5 box types x 2 weights (empty, +1 kg) x 2 motion types (impact-mitigating or
not) x 5 trials = 100 throws at 100 Hz from the side. This module makes that set without a
camera: each trial is a throw and a receiving motion of a planar human arm, rendered to the
keypoints a 2-D pose estimator would give (pixels, confidences, noise and drop-outs), so the
set goes through the same cleaning, retargeting and inverse dynamics as a real video.

* **Throw**: drag-free ballistic flight (the simulated cell has no air either) reaching a
  catch point near the chest after ``flight`` s with a given velocity.
* **Reach**: after a visual reaction time, a minimum-jerk movement of the hand to an initial,
  wrong estimate of the catch point, plus a late corrective minimum-jerk sub-movement that
  starts 55 % of the way through and ends on the true catch point at contact (the
  superposition model of Flash and Henis, 1991). Impact-mitigating catches arrive with the
  hand already moving along the box's path (35 % of its velocity); direct ones arrive at rest.
* **Absorption**: after contact hand and box move together from a share of the box's velocity
  to rest -- from 40 % over 0.22 s (+20 % for a loaded box) when mitigating, from 15 % over
  0.06 s when not.

The human arm is a three-segment chain (upper arm, forearm, hand) seen in the sagittal plane;
its angles come from planar IK of the hand point (elbow flexed), so every keypoint frame has
exactly known joint angles (what :mod:`tests` compare the pipeline's output with).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.learning.receive.keypoints import ARM_KEYPOINTS, KeypointStream

__all__ = ["BOX_TYPES", "HumanArm", "Trial", "render", "sample_trial", "simulate"]

FloatArray = NDArray[np.float64]
G = 9.81
FPS = 100.0
PIXEL_SIZE = 0.006
"""Metres per pixel in the throw's plane (a 672 x 376 image, the subject about 2 m away)."""
BOX_TYPES: tuple[tuple[str, float, float], ...] = (
    ("small cube", 0.10, 0.15),
    ("cube", 0.14, 0.25),
    ("flat box", 0.16, 0.30),
    ("tall box", 0.12, 0.35),
    ("large cube", 0.18, 0.45),
)
"""(name, edge m, empty mass kg) of the five box types; loaded boxes carry 1 kg more."""


@dataclass(frozen=True)
class HumanArm:
    """Segment lengths (m) and fixed trunk of the demonstrator."""

    upper: float = 0.30
    fore: float = 0.26
    hand: float = 0.09
    shoulder: tuple[float, float] = (0.0, 1.45)
    hip: tuple[float, float] = (-0.03, 0.95)


@dataclass(frozen=True)
class Trial:
    """One throw and how it is received (human scale, relative to the shoulder)."""

    catch: FloatArray
    """Where the hand meets the box, (2,), m."""
    velocity: FloatArray
    """Box velocity at the catch, (2,), m/s."""
    flight: float
    reaction: float
    estimate_error: FloatArray
    mitigating: bool
    box_mass: float
    hand_angle: float
    rest: FloatArray


def sample_trial(rng: np.random.Generator, mitigating: bool, box_mass: float) -> Trial:
    """A random throw around the chest, and the receiver's reaction and first estimate."""
    catch = np.array([0.34, -0.05]) + rng.uniform(-0.05, 0.05, 2)
    velocity = np.array([-rng.uniform(1.6, 2.5), -rng.uniform(0.8, 1.6)])
    return Trial(
        catch=catch,
        velocity=velocity,
        flight=float(rng.uniform(0.42, 0.58)),
        reaction=float(rng.uniform(0.10, 0.16)),
        estimate_error=rng.normal(0.0, 0.025, 2),
        mitigating=mitigating,
        box_mass=box_mass,
        hand_angle=float(rng.uniform(-0.1, 0.3)),
        rest=np.array([0.25, -0.30]) + rng.uniform(-0.03, 0.03, 2),
    )


def _quintic(
    t: FloatArray,
    t0: float,
    t1: float,
    p0: FloatArray,
    v0: FloatArray,
    p1: FloatArray,
    v1: FloatArray,
) -> FloatArray:
    """Quintic Hermite (zero end accelerations) from (p0, v0) at t0 to (p1, v1) at t1."""
    from yori.planning.trajectory import quintic_hermite_coefficients

    h = t1 - t0
    s = np.clip((t - t0) / h, 0.0, 1.0)[:, None, None]
    z = np.zeros_like(p0)
    c = quintic_hermite_coefficients(p0, v0, z, p1, v1, z, np.array([h]))  # (2, 6)
    pw = s ** np.arange(6)
    out = np.sum(c[None] * pw, axis=-1)
    after = t > t1
    out[after] = p1 + v1 * (t[after, None] - t1)
    return np.asarray(out, dtype=float)


def simulate(trial: Trial, times: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Hand point, hand angle and box centre over ``times`` (launch at t = 0)."""
    tc, z2 = trial.flight, np.zeros(2)
    launch = trial.catch - trial.velocity * tc + 0.5 * np.array([0.0, -G]) * tc * tc
    v0 = trial.velocity - np.array([0.0, -G]) * tc
    k_arrive, k_after, t_abs = (0.35, 0.4, 0.22) if trial.mitigating else (0.0, 0.15, 0.06)
    if trial.mitigating:
        t_abs *= 1.0 + 0.2 * (trial.box_mass > 1.0)
    guess = trial.catch + trial.estimate_error
    before = times <= tc
    tb = times[before]
    reach = _quintic(tb, trial.reaction, tc, trial.rest, z2, guess, k_arrive * trial.velocity)
    reach[tb < trial.reaction] = trial.rest
    t_k = trial.reaction + 0.55 * (tc - trial.reaction)
    reach += _quintic(tb, t_k, tc, z2, z2, -trial.estimate_error, z2) * (tb >= t_k)[:, None]
    va = k_after * trial.velocity
    ta = times[~before]
    stop = trial.catch + 0.5 * va * t_abs
    absorb = _quintic(ta, tc, tc + t_abs, trial.catch, va, stop, z2)
    absorb[ta > tc + t_abs] = stop
    hand = np.vstack([reach, absorb])
    box = launch + v0 * times[:, None] + 0.5 * np.array([0.0, -G]) * times[:, None] ** 2
    box[~before] = hand[~before]
    box[times < 0.0] = launch  # in the thrower's hands until the launch
    share = np.clip((times - trial.reaction) / (tc - trial.reaction), 0.0, 1.0)
    angle = trial.hand_angle * share**3 * (10 - 15 * share + 6 * share**2)
    return hand, angle, box


def arm_angles(arm: HumanArm, hand: FloatArray, angle: FloatArray) -> FloatArray:
    """Absolute segment angles (T, 3) putting the finger at ``hand`` (elbow flexed)."""
    wrist = hand - arm.hand * np.column_stack([np.cos(angle), np.sin(angle)])
    r = np.clip(np.linalg.norm(wrist, axis=1), 1e-6, (arm.upper + arm.fore) * (1 - 1e-6))
    cos_e = (r**2 - arm.upper**2 - arm.fore**2) / (2 * arm.upper * arm.fore)
    flex = np.arccos(np.clip(cos_e, -1.0, 1.0))
    a1 = np.arctan2(wrist[:, 1], wrist[:, 0]) - np.arctan2(
        arm.fore * np.sin(flex), arm.upper + arm.fore * np.cos(flex)
    )
    return np.column_stack([a1, a1 + flex, angle])


def render(
    arm: HumanArm,
    hand: FloatArray,
    angle: FloatArray,
    box: FloatArray,
    times: FloatArray,
    rng: np.random.Generator | None = None,
    noise_px: float = 0.8,
    dropout: float = 0.02,
) -> tuple[KeypointStream, FloatArray]:
    """Keypoints of the arm and box in the image (and the exact segment angles, (T, 3))."""
    a = arm_angles(arm, hand, angle)
    sh = np.asarray(arm.shoulder)
    steps = [
        l * np.column_stack([np.cos(a[:, i]), np.sin(a[:, i])])
        for i, l in enumerate((arm.upper, arm.fore, arm.hand))
    ]
    elbow = sh + steps[0]
    wrist = elbow + steps[1]
    finger = wrist + steps[2]
    T = times.size
    pts = [
        np.broadcast_to(np.asarray(arm.hip), (T, 2)),
        np.broadcast_to(sh, (T, 2)),
        elbow,
        wrist,
        finger,
        box + sh,
    ]
    xy = np.stack([np.column_stack([p[:, 0], -p[:, 1]]) / PIXEL_SIZE for p in pts], axis=1)
    xy = xy + np.array([200.0, 360.0])
    conf = np.ones(xy.shape[:2])
    if rng is not None:
        xy = xy + rng.normal(0.0, noise_px, xy.shape)
        conf = np.asarray(rng.uniform(0.7, 1.0, conf.shape), dtype=float)
        drop: NDArray[np.bool_] = rng.random(conf.shape) < dropout
        drop[[0, -1]] = False
        conf[drop] = rng.uniform(0.0, 0.2, int(drop.sum()))
        xy[drop] += rng.normal(0.0, 20.0, (int(drop.sum()), 2))
    return KeypointStream(times.copy(), xy, conf, ARM_KEYPOINTS, PIXEL_SIZE), a
