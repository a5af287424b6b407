"""The demonstration set: generation (seed 5.2.1's layout) and its file format.

**Generation.** :func:`generate` makes ``len(BOX_TYPES)`` x 2 weights x 2 motion types x
``trials`` demonstrations (the seed's 5 x 2 x 2 x 5 = 100 by default) with
:mod:`yori.learning.receive.human_model` and pushes each through :func:`~yori.learning.receive.demo.process`,
the same chain a real video goes through. 100 demonstrations take about a second.

**File format** (``.npz``, :func:`save` / :func:`load`). One NumPy zip archive holding flat,
frame-major columns named as in a LeRobot dataset -- ``timestamp``, ``episode_index``,
``frame_index``, ``observation.state`` (q, dq of the three pitch joints), ``observation.box``
(box centre and velocity in the arm's plane), ``action`` (the next frame's q), ``effort``
(inverse-dynamics torques), ``acceleration`` -- plus per-episode columns (``episode.contact``,
``episode.box_mass``, ``episode.scale``, ``episode.mitigating``, ``episode.box_type``,
``episode.trial``, ``episode.clipped``) and ``info`` (a JSON string: fps, joint names, units,
format version). Why not LeRobot's own layout (Parquet + MP4 + ``meta/``) or HDF5: both need a
dependency YORI does not otherwise have (pyarrow, h5py), the set is a few hundred kB of low-
dimensional arrays with no video, and NumPy reads it in milliseconds; the column names make a
conversion to LeRobot a copy of columns. Loading never unpickles (``allow_pickle=False``).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from yori.exceptions import InvalidInputError
from yori.learning.receive.demo import RATE, Demonstration, process
from yori.learning.receive.human_model import BOX_TYPES, HumanArm, render, sample_trial, simulate
from yori.learning.receive.retarget import PITCH_JOINTS, ArmPlane
from yori.robot.model import RobotModel

__all__ = ["FORMAT_VERSION", "LOAD", "generate", "load", "save"]

FORMAT_VERSION = 1
LOAD = 1.0
"""Extra mass of a weighted box, kg (the seed's 1 kg)."""
AFTER_CONTACT = 0.6
"""Human-time seconds recorded after the catch."""


def generate(
    trials: int = 5,
    seed: int = 0,
    robot: RobotModel | None = None,
    box_types: Sequence[tuple[str, float, float]] = BOX_TYPES,
) -> list[Demonstration]:
    """The demonstration set (module docstring), seeded."""
    if trials < 1:
        raise InvalidInputError(f"trials must be at least 1, got {trials}")
    robot = robot or RobotModel.load()
    plane = ArmPlane.of(robot, "right", np.zeros(robot.nq))
    rng = np.random.default_rng(seed)
    arm = HumanArm()
    demos: list[Demonstration] = []
    for b, (name, _edge, empty) in enumerate(box_types):
        for loaded in (False, True):
            mass = empty + (LOAD if loaded else 0.0)
            for mitigating in (False, True):
                for k in range(trials):
                    trial = sample_trial(rng, mitigating, mass)
                    t = np.arange(-0.1, trial.flight + AFTER_CONTACT, 1.0 / 100.0, dtype=np.float64)
                    hand, angle, box = simulate(trial, t)
                    stream, _ = render(arm, hand, angle, box, t, rng)
                    meta = {
                        "box_type": b,
                        "box_name": name,
                        "loaded": loaded,
                        "mitigating": mitigating,
                        "trial": k,
                    }
                    demos.append(process(stream, robot, plane, mass, meta=meta))
    return demos


def save(path: str | Path, demos: Sequence[Demonstration]) -> None:
    """Write ``demos`` in the format of the module docstring."""
    if not demos:
        raise InvalidInputError("no demonstrations to save")
    cols: dict[str, list[np.ndarray]] = {
        k: []
        for k in (
            "timestamp",
            "episode_index",
            "frame_index",
            "observation.state",
            "observation.box",
            "action",
            "effort",
            "acceleration",
        )
    }
    for i, d in enumerate(demos):
        n = d.times.size
        cols["timestamp"].append(d.times)
        cols["episode_index"].append(np.full(n, i))
        cols["frame_index"].append(np.arange(n))
        cols["observation.state"].append(np.hstack([d.q, d.dq]))
        cols["observation.box"].append(np.hstack([d.box, d.box_velocity]))
        cols["action"].append(np.vstack([d.q[1:], d.q[-1:]]))
        cols["effort"].append(d.tau)
        cols["acceleration"].append(d.ddq)
    arrays = {k: np.concatenate(v) for k, v in cols.items()}
    meta = [d.meta for d in demos]
    arrays.update(
        {
            "episode.contact": np.array([d.contact for d in demos]),
            "episode.box_mass": np.array([d.box_mass for d in demos]),
            "episode.scale": np.array([d.scale for d in demos]),
            "episode.clipped": np.array([d.clipped for d in demos]),
            "episode.mitigating": np.array([bool(m.get("mitigating", False)) for m in meta]),
            "episode.box_type": np.array([int(m.get("box_type", -1)) for m in meta]),
            "episode.trial": np.array([int(m.get("trial", -1)) for m in meta]),
        }
    )
    info = {
        "format": "yori-receive-demos",
        "version": FORMAT_VERSION,
        "fps": RATE,
        "joints": list(PITCH_JOINTS),
        "units": {"angle": "rad", "length": "m", "torque": "N m", "time": "s", "mass": "kg"},
        "episodes": len(demos),
    }
    arrays["info"] = np.array(json.dumps(info))
    np.savez_compressed(Path(path), **arrays)  # type: ignore[arg-type]


def load(path: str | Path) -> list[Demonstration]:
    """Read a file written by :func:`save`; a clear error for anything else."""
    p = Path(path)
    if not p.is_file():
        raise InvalidInputError(f"no demonstration file at {p}")
    try:
        with np.load(p, allow_pickle=False) as z:
            info = json.loads(str(z["info"]))
            a = {k: z[k] for k in z.files}
    except (OSError, ValueError, KeyError) as exc:
        raise InvalidInputError(f"{p} is not a YORI demonstration file: {exc}") from None
    if info.get("format") != "yori-receive-demos" or info.get("version") != FORMAT_VERSION:
        raise InvalidInputError(f"{p}: unsupported demonstration format {info}")
    demos = []
    ep = a["episode_index"]
    for i in range(int(info["episodes"])):
        m = ep == i
        st, bx = a["observation.state"][m], a["observation.box"][m]
        meta = {
            "box_type": int(a["episode.box_type"][i]),
            "trial": int(a["episode.trial"][i]),
            "mitigating": bool(a["episode.mitigating"][i]),
            "loaded": bool(a["episode.box_mass"][i] > LOAD),
        }
        demos.append(
            Demonstration(
                a["timestamp"][m],
                st[:, :3],
                st[:, 3:],
                a["acceleration"][m],
                a["effort"][m],
                bx[:, :2],
                bx[:, 2:],
                int(a["episode.contact"][i]),
                float(a["episode.box_mass"][i]),
                float(a["episode.scale"][i]),
                int(a["episode.clipped"][i]),
                meta,
            )
        )
    return demos
