"""Demonstrations -> policy training data: observations, actions, returns, normalisation.

The seed's problem setup (5.3.1): learn ``p(a | o)`` from demonstrations. Here, at the policy
rate :data:`POLICY_DT` (every second 100 Hz frame):

* observation ``o_t`` (10): the box centre and velocity in the arm's plane (u, w; after the
  catch the box is in the hand) and the three pitch joints' angles and velocities -- what a
  camera and the joint encoders give (the velocities as the run time measures them: backward
  differences over one policy step); the seed's policies take images through a visual encoder,
  YORI's take the low-dimensional state the keypoint pipeline produces;
* action ``a_t`` (3): the pitch joints' change over the next policy step, ``q_{t+1} - q_t``;
* return ``y`` (one per episode): minus the impact impulse, ``-m |v_box - v_hand|`` at contact
  (N s), which is what impact mitigation lowers; the Latent Plan Transformer is conditioned on
  it (a high return asks for a mitigating plan).

Episodes start at the throw (the box leaves the thrower's hand) and end with the recording.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from yori.learning.receive.demo import RATE, Demonstration
from yori.learning.receive.retarget import ArmPlane

__all__ = [
    "ACT_DIM",
    "OBS_DIM",
    "POLICY_DT",
    "Episodes",
    "Normaliser",
    "observation",
    "to_episodes",
]

FloatArray = NDArray[np.float64]
POLICY_DT = 0.02
"""Policy step, s (50 Hz)."""
OBS_DIM = 10
ACT_DIM = 3


def observation(box: FloatArray, box_v: FloatArray, q: FloatArray, dq: FloatArray) -> FloatArray:
    """The policy's observation vector(s) (module docstring)."""
    return np.concatenate([box, box_v, q, dq], axis=-1)


@dataclass(frozen=True)
class Normaliser:
    """Per-dimension mean and spread of observations and actions (and the return's)."""

    obs_mean: FloatArray
    obs_std: FloatArray
    act_mean: FloatArray
    act_std: FloatArray
    ret_mean: float
    ret_std: float

    def obs(self, o: FloatArray) -> FloatArray:
        return (o - self.obs_mean) / self.obs_std

    def act(self, a: FloatArray) -> FloatArray:
        return (a - self.act_mean) / self.act_std

    def unact(self, a: FloatArray) -> FloatArray:
        return a * self.act_std + self.act_mean

    def ret(self, y: FloatArray | float) -> FloatArray:
        return np.asarray((np.asarray(y) - self.ret_mean) / self.ret_std, dtype=float)

    def to_dict(self) -> dict[str, list[float]]:
        return {k: np.atleast_1d(getattr(self, k)).tolist() for k in self.__dataclass_fields__}

    @classmethod
    def from_dict(cls, d: dict[str, list[float]]) -> Normaliser:
        a = {k: np.asarray(v, dtype=float) for k, v in d.items()}
        return cls(
            a["obs_mean"],
            a["obs_std"],
            a["act_mean"],
            a["act_std"],
            float(a["ret_mean"][0]),
            float(a["ret_std"][0]),
        )


@dataclass(frozen=True)
class Episodes:
    """Padded episodes for training: obs (E, T, 10), act (E, T, 3), mask (E, T), ret (E,)."""

    obs: FloatArray
    act: FloatArray
    mask: NDArray[np.bool_]
    ret: FloatArray
    q0: FloatArray
    """Mean starting pitch angles (the policy's ready pose), (3,)."""
    norm: Normaliser


def _impulse(d: Demonstration, plane: ArmPlane) -> float:
    hand = plane.fk(d.q)[2]
    v_hand = np.gradient(hand, d.times, axis=0)
    k = d.contact
    before = max(k - 3, 0)
    return float(d.box_mass * np.linalg.norm(d.box_velocity[before] - v_hand[k]))


def to_episodes(demos: Sequence[Demonstration], plane: ArmPlane) -> Episodes:
    """Subsample to the policy rate, cut at the throw, pad and normalise (module docstring)."""
    step = max(1, round(POLICY_DT * RATE))
    obs_l, act_l, ret_l, q0_l = [], [], [], []
    for d in demos:
        start = int(np.searchsorted(d.times, 0.1 * np.sqrt(d.scale)))  # launch (0.1 s human)
        idx = np.arange(start, d.times.size, step)
        hand = plane.fk(d.q)[2]
        v_hand = np.gradient(hand, d.times, axis=0)
        box = np.where((np.arange(d.times.size) >= d.contact)[:, None], hand, d.box)
        box_v = np.where((np.arange(d.times.size) >= d.contact)[:, None], v_hand, d.box_velocity)
        qi = d.q[idx]
        dq = np.vstack([np.zeros((1, ACT_DIM)), np.diff(qi, axis=0) / POLICY_DT])  # as measured
        o = observation(box[idx], box_v[idx], qi, dq)
        a = np.diff(d.q[idx], axis=0)
        obs_l.append(o[:-1])
        act_l.append(a)
        ret_l.append(-_impulse(d, plane))
        q0_l.append(d.q[idx[0]])
    T = max(len(o) for o in obs_l)
    E = len(obs_l)
    obs = np.zeros((E, T, OBS_DIM))
    act = np.zeros((E, T, ACT_DIM))
    mask = np.zeros((E, T), dtype=bool)
    for i, (o, a) in enumerate(zip(obs_l, act_l, strict=True)):
        obs[i, : len(o)], act[i, : len(a)], mask[i, : len(o)] = o, a, True
    o_all, a_all, ret = obs[mask], act[mask], np.array(ret_l)
    norm = Normaliser(
        o_all.mean(0),
        o_all.std(0) + 1e-6,
        a_all.mean(0),
        a_all.std(0) + 1e-6,
        float(ret.mean()),
        float(ret.std() + 1e-6),
    )
    return Episodes(obs, act, mask, ret, np.mean(q0_l, axis=0), norm)
