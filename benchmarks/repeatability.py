"""ISO 9283 pose repeatability in simulation (seed Tables 2.5/2.6): 4 points x 30 cycles.

Usage::

    python benchmarks/repeatability.py [--cycles 30] [--noise 2e-4] [--figures docs/figures/control]

Inverse dynamics drives the left arm through the four points of
:mod:`yori.control.experiments` with encoder noise (white, ``--noise`` rad on the reported
positions, 0.02 rad/s on the velocities), Coulomb friction and rotor inertia on and the 2 kg
payload. At the end of each dwell the *true* tool point (what motion capture sees) is
recorded. Per point: the mean distance to the barycentre (the seed's "deviation") and ISO
9283's RP = mean + 3 std of that distance.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from yori._optional import require
from yori.control import ControlLoop, InverseDynamicsController
from yori.control.experiments import REPEATABILITY_POINTS, sequence_trajectory
from yori.hardware.backend import JointState
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel

SEED_MM = (0.585, 0.264, 0.681, 0.443)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--cycles", type=int, default=30)
    ap.add_argument("--noise", type=float, default=2e-4)
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--figures", type=Path, default=Path("docs/figures/control"))
    args = ap.parse_args()
    dwell = 0.3
    points = list(REPEATABILITY_POINTS) * args.cycles + [REPEATABILITY_POINTS[0]]
    home = (0.0, 0.0, -0.5, 0.7, 0.0, 0.0)
    traj = sequence_trajectory(points, args.speed, dwell=dwell, start=home)
    # sample the tool point at the end of every dwell that follows a move to a point
    knots = traj.times
    ends = [knots[i] for i in range(3, len(knots), 2)][: 4 * args.cycles]
    ticks = {round(t / 0.001) - 1: i for i, t in enumerate(ends)}
    opts = SimOptions(
        payloads={"left": 2.0},
        rotor_inertia=True,
        friction=True,
        encoder_noise=args.noise,
        velocity_noise=0.02,
        seed=1,
    )
    model = RobotModel.load(payloads={"left": 2.0}, armature=True)
    q0 = np.zeros(11)
    q0[:6] = home
    hits = np.zeros((len(ends), 3))
    with MujocoBackend(opts, q0=q0) as sim:

        def on_tick(k: int, state: JointState) -> None:
            if k in ticks:
                hits[ticks[k]] = sim.site_pose("left_tcp")[:3, 3]

        result = ControlLoop(sim).run(InverseDynamicsController(model), traj, on_tick=on_tick)
    print(f"run: {result.status.value}, {result.ticks} ticks, {args.cycles} cycles")
    per_point = hits.reshape(args.cycles, 4, 3)
    print("point  mean deviation (mm)  RP = l + 3 S_l (mm)  seed (mm)")
    means = []
    for p in range(4):
        xyz = per_point[:, p]
        dist = np.linalg.norm(xyz - xyz.mean(axis=0), axis=1)
        means.append(dist.mean())
        rp = dist.mean() + 3.0 * dist.std(ddof=1)
        print(
            f"P{p + 1}     {dist.mean() * 1e3:10.3f}          {rp * 1e3:10.3f}          "
            f"{SEED_MM[p]:.3f}"
        )
    print(f"mean   {np.mean(means) * 1e3:10.3f}                              0.493")
    plt = require("matplotlib.pyplot")
    args.figures.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.4))
    for p, ax in enumerate(axes):
        xyz = per_point[:, p] - per_point[:, p].mean(axis=0)
        ax.scatter(xyz[:, 0] * 1e3, xyz[:, 2] * 1e3, s=10)
        ax.set_title(f"P{p + 1}: {means[p] * 1e3:.3f} mm")
        ax.set_xlabel("x - mean (mm)")
        ax.set_aspect("equal", "datalim")
    axes[0].set_ylabel("z - mean (mm)")
    fig.suptitle(f"Repeatability, {args.cycles} cycles, noise {args.noise} rad, friction on")
    fig.tight_layout()
    out = args.figures / "repeatability.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
