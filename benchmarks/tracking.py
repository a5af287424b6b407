"""Seed 2.3.1 tracking experiment: PD vs inverse dynamics, 1 and 3 rad/s, 0/1/2 kg payload.

Usage::

    python benchmarks/tracking.py [--figures docs/figures/control] [--points 9]

The left arm runs the nine-position sequence of :mod:`yori.control.experiments` in MuJoCo
(rotor inertia on, the payload as a point mass at the tool point). PD knows the robot but not
the payload (gravity compensation of the bare arm); inverse dynamics uses the loaded model.
Prints RMS and max tool-point error per axis (mm) and writes the PNGs of Figs. 2.16-2.33.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from yori._optional import require
from yori.control import ControlLoop, InverseDynamicsController, PDController, SafetyGuard
from yori.control.experiments import TRACKING_SEQUENCE, sequence_trajectory, tracking_errors
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--figures", type=Path, default=Path("docs/figures/control"))
    ap.add_argument("--points", type=int, default=9)
    args = ap.parse_args()
    plt = require("matplotlib.pyplot")
    args.figures.mkdir(parents=True, exist_ok=True)
    q0 = np.zeros(11)
    q0[:6] = TRACKING_SEQUENCE[0]
    nominal = RobotModel.load(armature=True)
    print(
        "speed  payload  controller        status     RMS x/y/z (mm)          max x/y/z (mm)"
        "          RMS |e| (mm)"
    )
    for speed in (1.0, 3.0):
        traj = sequence_trajectory(TRACKING_SEQUENCE[: args.points], speed)
        fig, axes = plt.subplots(3, 3, figsize=(13, 8), sharex=True)
        for col, mass in enumerate((0.0, 1.0, 2.0)):
            loaded = RobotModel.load(payloads={"left": mass}, armature=True)
            opts = SimOptions(payloads={"left": mass}, rotor_inertia=True)
            for name, ctrl in (
                ("pd", PDController(nominal)),
                ("inverse_dynamics", InverseDynamicsController(loaded)),
            ):
                with MujocoBackend(opts, q0=q0) as sim:
                    guard = SafetyGuard.for_robot(torque_scale=1.5)
                    result = ControlLoop(sim, guard, record=True).run(ctrl, traj)
                assert result.recording is not None
                e = tracking_errors(loaded, result.recording)
                print(
                    f"{speed:4.0f}  {mass:5.0f} kg  {name:17s} {result.status.value:9s}  "
                    f"{' '.join(f'{v:6.2f}' for v in e.rms * 1e3)}   "
                    f"{' '.join(f'{v:6.2f}' for v in e.max * 1e3)}   {e.rms_norm * 1e3:8.3f}"
                )
                for axis in range(3):
                    ax = axes[axis, col]
                    if name == "pd":
                        ax.plot(
                            result.recording.t, e.ee_ref[:, axis], "k--", lw=1, label="reference"
                        )
                    ax.plot(result.recording.t, e.ee[:, axis], lw=1, label=name)
                    ax.set_ylabel(f"{'xyz'[axis]} (m)")
            axes[0, col].set_title(f"{speed:.0f} rad/s, {mass:.0f} kg")
        axes[0, 0].legend(fontsize=7)
        for ax in axes[-1]:
            ax.set_xlabel("t (s)")
        fig.suptitle("Left tool point: PD vs inverse dynamics (seed Figs. 2.16-2.33)")
        fig.tight_layout()
        out = args.figures / f"tracking_{speed:.0f}rads.png"
        fig.savefig(out, dpi=90)
        plt.close(fig)
        print(f"wrote {out}")


if __name__ == "__main__":
    main()
