"""``yori-cli robot``: facts about the robot, forward and inverse kinematics.

Usage::

    yori-cli robot info [--json]
    yori-cli robot fk --arm left --q 0,0,0,0,0,0 [--convention dh|model] [--json]
    yori-cli robot ik --arm left --position 0.6,0.3,-0.2 [--rotation R11,...,R33] [--all] [--json]

Q1..Q6 are waist, shoulder yaw, shoulder pitch, elbow pitch, wrist pitch, wrist roll in rad. The
pose printed is the arm's ``ee`` frame (DH frame 6, seed eq. 2.8) in the body frame: ``position``
(3 numbers, m) and ``rotation`` (3x3, row-major). A list may start with a minus sign
(``--q -0.1,0.2,0.3,0.4,0.5,0.6``); every value must be finite.
"""

from __future__ import annotations

import argparse
import json
import math
from typing import Any

from yori.exceptions import InvalidInputError

__all__ = ["register"]


def _floats(text: str, n: int, what: str) -> list[float]:
    """``n`` finite comma-separated numbers (a leading minus is fine: ``--q -0.1,0.2,...``)."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        raise InvalidInputError(
            f"{what}: expected {n} comma-separated numbers, got {text!r}"
        ) from None
    if len(values) != n:
        raise InvalidInputError(f"{what}: expected {n} comma-separated numbers, got {len(values)}")
    bad = [i + 1 for i, v in enumerate(values) if not math.isfinite(v)]
    if bad:
        raise InvalidInputError(
            f"{what}: value {bad[0]} is {text.split(',')[bad[0] - 1].strip()!r}; "
            "every value must be a finite number"
        )
    return values


def register(sub: Any) -> None:
    p = sub.add_parser("robot", help="robot facts, forward and inverse kinematics")
    rsub = p.add_subparsers(dest="robot_command", metavar="ROBOT_COMMAND")
    rsub.required = True

    info = rsub.add_parser("info", help="joints, limits, actuators, masses")
    info.add_argument("--json", action="store_true", help="print JSON")
    info.set_defaults(func=_info)

    fk = rsub.add_parser("fk", help="tool pose of one arm for six chain joint values")
    fk.add_argument("--arm", required=True, choices=("left", "right"))
    fk.add_argument("--q", required=True, help="Q1,...,Q6: waist + 5 arm joints, rad")
    fk.add_argument("--convention", choices=("dh", "model"), default="model")
    fk.add_argument("--frame", choices=("ee", "tcp"), default="ee")
    fk.add_argument("--json", action="store_true", help="print JSON")
    fk.set_defaults(func=_fk)

    ik = rsub.add_parser("ik", help="analytic inverse kinematics of one arm (ee frame)")
    ik.add_argument("--arm", required=True, choices=("left", "right"))
    ik.add_argument("--position", required=True, help="x,y,z in the body frame, m")
    ik.add_argument(
        "--rotation", help="R11,...,R33 row-major; omitted: keep tool axis forward (+x)"
    )
    ik.add_argument("--convention", choices=("dh", "model"), default="model")
    ik.add_argument("--all", action="store_true", help="print every branch, not only the best")
    ik.add_argument("--json", action="store_true", help="print JSON")
    ik.set_defaults(func=_ik)


def _info(args: argparse.Namespace) -> int:
    import mujoco

    from yori.robot.description import load_description
    from yori.robot.paths import model_dir

    desc = load_description()
    mj = mujoco.MjModel.from_xml_path(str(model_dir(desc.name) / "robot.xml"))
    joints: list[dict[str, Any]] = []
    for j in desc.joints:
        joints.append(
            {
                "name": j.name,
                "bear_id": j.bear_id,
                "lower": j.lower,
                "upper": j.upper,
                "velocity_limit": j.velocity_limit,
                "actuator": j.actuator.model,
                "continuous_torque": j.actuator.continuous_torque,
                "peak_torque": j.actuator.peak_torque,
            }
        )
    masses = {
        mj.body(i).name: float(mj.body_mass[i]) for i in range(1, mj.nbody) if mj.body_mass[i] > 0
    }
    if args.json:
        out = {
            "name": desc.name,
            "joints": joints,
            "link_masses": masses,
            "total_mass": sum(masses.values()),
        }
        print(json.dumps(out, indent=2))
        return 0
    print(f"{desc.name}: {len(joints)} joints, moving mass {sum(masses.values()):.2f} kg")
    print(
        f"{'joint':22s} {'id':>3s} {'lower':>7s} {'upper':>7s} {'vel':>5s}  {'actuator':16s} {'cont':>5s} {'peak':>5s}"
    )
    for row in joints:
        print(
            f"{row['name']:22s} {row['bear_id']:3d} {row['lower']:7.2f} {row['upper']:7.2f} {row['velocity_limit']:5.1f}"
            f"  {row['actuator']:16s} {row['continuous_torque']:5.1f} {row['peak_torque']:5.1f}"
        )
    print("link masses (kg): " + ", ".join(f"{k} {v:.3f}" for k, v in masses.items()))
    return 0


def _pose_dict(T: Any) -> dict[str, Any]:
    return {
        "position": [float(v) for v in T[:3, 3]],
        "rotation": [[float(v) for v in row] for row in T[:3, :3]],
    }


def _fk(args: argparse.Namespace) -> int:
    import numpy as np

    from yori.robot import dh

    q = np.array(_floats(args.q, 6, "--q"))
    theta = q if args.convention == "dh" else dh.model_to_dh(q)
    T = dh.fk_dh(args.arm, theta)
    if args.frame == "tcp":
        from yori.robot.description import load_description

        T = T.copy()
        T[:3, 3] += load_description().tcp_offset * T[:3, 2]
    pose = _pose_dict(T)
    if args.json:
        print(json.dumps(pose))
    else:
        p = pose["position"]
        print(f"{args.arm} {args.frame} position [m]: {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}")
        for row in pose["rotation"]:
            print("  " + " ".join(f"{v: .6f}" for v in row))
    return 0


def _ik(args: argparse.Namespace) -> int:
    import numpy as np

    position = _floats(args.position, 3, "--position")
    rotation = None
    if args.rotation:
        rotation = np.array(_floats(args.rotation, 9, "--rotation")).reshape(3, 3)
        if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-6):
            raise InvalidInputError("--rotation is not a rotation matrix (R R^T != I)")
    from yori.planning.ik.cli_support import ik_command

    branches: list[dict[str, Any]] = ik_command(
        args.arm,
        position,
        None if rotation is None else rotation.tolist(),
        args.all,
        args.convention,
    )
    if args.json:
        print(json.dumps(branches, indent=None))
        return 0
    for b in branches:
        q = " ".join(f"{v: .6f}" for v in b["q"])
        print(f"{q}   {'within limits' if b['within_limits'] else 'OUTSIDE limits'}")
    return 0
