"""Seed 2.3.3: jerk-optimised MPC vs inverse dynamics on a quintic reference, and a push.

Usage::

    python benchmarks/mpc_recovery.py [--force 40] [--figures docs/figures/control]

Both controllers follow the same two-segment quintic of the left arm (1 rad/s, 2 kg). Reported:
joint tracking error, torque smoothness (RMS and peak torque rate, peak torque), and -- with a
push of ``--force`` N on the tool point for 50 ms mid-motion -- the peak deviation and the time
until the tool point is back within 1 mm of the reference (seed Figs. 2.34/2.35).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from yori._optional import require
from yori.control import ControlLoop, InverseDynamicsController, JerkMPCController, SafetyGuard
from yori.control.experiments import TRACKING_SEQUENCE, sequence_trajectory, tracking_errors
from yori.hardware.backend import JointState
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.robot.model import RobotModel

PUSH_AT = 1.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--force", type=float, default=40.0)
    ap.add_argument("--figures", type=Path, default=Path("docs/figures/control"))
    args = ap.parse_args()
    plt = require("matplotlib.pyplot")
    model = RobotModel.load(payloads={"left": 2.0}, armature=True)
    traj = sequence_trajectory(TRACKING_SEQUENCE[:3], 1.0)
    q0 = np.zeros(11)
    q0[:6] = TRACKING_SEQUENCE[0]
    opts = SimOptions(payloads={"left": 2.0}, rotor_inertia=True)
    runs = {}
    print(
        "case   controller        joint RMS (mrad)  RMS dtau/dt (Nm/s)  peak dtau/dt  peak |tau|"
        "  peak dev (mm)  back <1 mm (s)  MPC solve median (ms)"
    )
    for push in (False, True):
        for name in ("inverse_dynamics", "mpc"):
            ctrl = (
                InverseDynamicsController(model)
                if name == "inverse_dynamics"
                else JerkMPCController(model, traj, horizon=20, step=0.01)
            )
            with MujocoBackend(opts, q0=q0) as sim:

                def on_tick(
                    k: int, state: JointState, sim: MujocoBackend = sim, push: bool = push
                ) -> None:
                    if push and k == round(PUSH_AT / 0.001):
                        sim.apply_wrench("left_tcp", (0.0, args.force, 0.0), duration=0.05)

                guard = SafetyGuard.for_robot(tracking_error=1.0)
                result = ControlLoop(sim, guard, record=True).run(ctrl, traj, on_tick=on_tick)
            rec = result.recording
            assert rec is not None
            e = tracking_errors(model, rec)
            err = np.linalg.norm(e.ee - e.ee_ref, axis=1)
            rate = np.diff(rec.tau[:, :6], axis=0) / 0.001
            after = rec.t >= PUSH_AT
            late = np.nonzero(after & (err > 1e-3))[0]
            back = (rec.t[late[-1]] - PUSH_AT) if push and late.size else 0.0
            solve = np.median(getattr(ctrl, "solve_times", [np.nan])) * 1e3
            case = "push" if push else "free"
            print(
                f"{case:6s} {name:17s} {e.joint_rms * 1e3:12.3f} {np.sqrt(np.mean(rate**2)):17.1f} "
                f"{np.abs(rate).max():13.0f} {np.abs(rec.tau[:, :6]).max():10.1f} "
                f"{err[after].max() * 1e3:13.2f} {back:14.3f} {solve:12.2f}   [{result.status.value}]"
            )
            runs[(case, name)] = rec
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for col, case in enumerate(("free", "push")):
        for name, style in (("inverse_dynamics", "-"), ("mpc", "-")):
            rec = runs[(case, name)]
            if name == "inverse_dynamics":
                axes[0, col].plot(rec.t, rec.q_ref[:, 1:4], "k--", lw=0.8)
            axes[0, col].plot(
                rec.t, rec.q[:, 1:4], style, lw=1, label=[f"{name} j{i}" for i in (1, 2, 3)]
            )
            axes[1, col].plot(
                rec.t, rec.tau[:, 1:4], style, lw=0.8, label=[f"{name} j{i}" for i in (1, 2, 3)]
            )
        axes[0, col].set_title(f"{case}: joint positions (dashed: quintic reference)")
        axes[1, col].set_title(f"{case}: joint torques")
        axes[1, col].set_xlabel("t (s)")
    axes[0, 0].set_ylabel("q (rad)")
    axes[1, 0].set_ylabel("tau (N m)")
    axes[1, 1].legend(fontsize=6, ncol=2)
    fig.tight_layout()
    args.figures.mkdir(parents=True, exist_ok=True)
    out = args.figures / "mpc_vs_quintic.png"
    fig.savefig(out, dpi=90)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
