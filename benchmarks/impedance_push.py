"""Impedance under a push: the compliant arm yields by F/K and returns, the stiff arm holds.

Usage::

    python benchmarks/impedance_push.py [--force 10] [--figures docs/figures/control]

The left arm holds its pose under impedance control (rotor inertia on); a constant force of
``--force`` N pushes its tool point up for 1.5 s, then lets go. Prints the displacement at the
end of the push against F/K, the peak, and the residual 1.5 s after the release.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from yori._optional import require
from yori.control import ArmImpedance, ControlLoop, ImpedanceController, Reference
from yori.control.experiments import TRACKING_SEQUENCE
from yori.hardware.backend import JointState
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel

PUSH_S, TOTAL_S = 1.5, 3.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--force", type=float, default=10.0)
    ap.add_argument("--figures", type=Path, default=Path("docs/figures/control"))
    args = ap.parse_args()
    plt = require("matplotlib.pyplot")
    model = RobotModel.load(armature=True)
    q0 = np.zeros(11)
    q0[:6] = TRACKING_SEQUENCE[0]
    force = np.array([0.0, 0.0, args.force])
    fig, ax = plt.subplots(figsize=(8, 4))
    print("arm        K (N/m)  dz at end of push (mm)  F/K (mm)  peak (mm)  residual (mm)")
    for label, imp in (("compliant", ArmImpedance.compliant()), ("stiff", ArmImpedance.stiff())):
        ctrl = ImpedanceController(model, {"left": imp})
        trace: list[tuple[float, float]] = []
        with MujocoBackend(SimOptions(rotor_inertia=True), q0=q0) as sim:
            home = sim.site_pose("left_tcp")[:3, 3].copy()
            sim.apply_wrench("left_tcp", force, duration=PUSH_S)

            def on_tick(
                k: int,
                state: JointState,
                sim: MujocoBackend = sim,
                trace: list[tuple[float, float]] = trace,
                home: np.ndarray = home,
            ) -> None:
                trace.append((k * 0.001, float(sim.site_pose("left_tcp")[2, 3] - home[2])))

            result = ControlLoop(sim).run(
                ctrl, lambda t: Reference.hold(q0, t), TOTAL_S, on_tick=on_tick
            )
        t, dz = np.array(trace).T
        end = dz[np.searchsorted(t, PUSH_S) - 1]
        k = imp.stiffness[2]
        print(
            f"{label:10s} {k:7.0f} {end * 1e3:20.2f} {args.force / k * 1e3:10.2f} "
            f"{dz.max() * 1e3:9.2f} {abs(dz[-1]) * 1e3:12.3f}   [{result.status.value}]"
        )
        ax.plot(t, dz * 1e3, label=f"{label} (K = {k:.0f} N/m)")
    ax.axvspan(0.0, PUSH_S, color="0.9", label=f"{args.force:.0f} N push")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("tool point z displacement (mm)")
    ax.legend()
    fig.tight_layout()
    args.figures.mkdir(parents=True, exist_ok=True)
    out = args.figures / "impedance_push.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
