"""BEAR bus cycle time: 11 actuators, three synchronous emulated buses (waist, left, right).

Usage::

    python benchmarks/bear_bus.py [--ticks 5000] [--plant rigid|mujoco]

One tick is ``BearBackend.write_command``: 11 realtime command frames encoded and sent (each
answered inside ``send()`` by the firmware model), 11 replies collected, decoded and checked.
The ``rigid`` plant isolates the bus path; ``mujoco`` adds the physics step of the full robot.
"""

from __future__ import annotations

import argparse
import gc
import os
import time

import numpy as np

from yori.hardware.backend import Backend, JointCommand
from yori.hardware.bear.backend import BearBackend, nodes_from_description
from yori.hardware.bear.driver import NodeSpec
from yori.hardware.bear.plant import RigidJointPlant


def _joints() -> tuple[NodeSpec, ...]:
    try:
        return nodes_from_description()
    except Exception:  # the description may be missing in a partial checkout
        return tuple(NodeSpec(i, f"j{i}", 1.0, -2.0, 2.0, 6.0, 30.0) for i in range(1, 12))


def run(ticks: int, plant_kind: str) -> np.ndarray:
    joints = _joints()
    names = [j.joint for j in joints]
    plant: Backend
    if plant_kind == "mujoco":
        from yori.hardware.sim import MujocoBackend

        plant = MujocoBackend()
    else:
        plant = RigidJointPlant(names, inertia=0.05)
    n = len(joints)
    big = np.array([j.torque_constant > 1.0 for j in joints])  # Panda BEAR Plus vs Koala
    kp, kd = np.where(big, 100.0, 10.0), np.where(big, 5.0, 0.3)
    cmd = JointCommand(np.zeros(n), np.zeros(n), np.zeros(n), kp, kd)
    times = np.empty(ticks)
    with BearBackend(joints=joints, emulate=True, plant=plant) as robot:
        for _ in range(200):  # warm-up
            robot.write_command(cmd)
        for k in range(ticks):
            t0 = time.perf_counter()
            robot.write_command(cmd)
            times[k] = time.perf_counter() - t0
        faults = robot.faults()
    if faults:
        raise SystemExit(f"faults during the benchmark: {faults}")
    return times


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--plant", choices=("rigid", "mujoco"), default="rigid")
    ap.add_argument("--no-gc", action="store_true", help="disable the garbage collector")
    args = ap.parse_args()
    if args.no_gc:
        gc.disable()
    t = run(args.ticks, args.plant) * 1e3
    load = os.getloadavg()[0]
    print(
        f"BEAR bus: 11 actuators, 3 buses, plant={args.plant}, gc={'off' if args.no_gc else 'on'}, "
        f"{os.cpu_count()} CPUs, load average {load:.2f}"
    )
    print("| ticks | under 1 ms | p50 (ms) | p99 (ms) | max (ms) |")
    print("|---|---|---|---|---|")
    print(
        f"| {args.ticks} | {100.0 * np.mean(t < 1.0):.1f} % | {np.percentile(t, 50):.3f} "
        f"| {np.percentile(t, 99):.3f} | {t.max():.3f} |"
    )


if __name__ == "__main__":
    main()
