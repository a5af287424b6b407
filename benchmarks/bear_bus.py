"""BEAR bus tick budget: 11 actuators, three synchronous emulated buses (waist, left, right).

Usage::

    python benchmarks/bear_bus.py [--ticks 5000] [--plant rigid|mujoco] [--no-gc]

Each row is one 1 kHz tick's cost as a share of the 1 ms budget (median, p99, max) and the
share of ticks that fit:

- ``driver``: ``BearBackend.write_command`` minus the time the emulated nodes spend answering
  inside ``send()`` (firmware model and plant step): what the host pays per tick on real buses
  besides the wire (11 command frames encoded and sent, 11 replies decoded and checked).
- ``driver + emulator``: the whole ``write_command`` with the emulated nodes and the plant.
- ``+ controllers + guard``: the executor's stiff inverse dynamics on all 11 joints and the
  compliant left arm's impedance law (the one profile, :mod:`yori.control.profile`), then the
  safety guard, then the bus tick.
- ``+ logging``: the same with the run log's joint-state and joint-command channels (MCAP, zstd)
  written from the tick, as the executor does.

The ``rigid`` plant (independent joints) isolates the host path; ``mujoco`` adds the physics
step of the full robot to the emulator's share.
"""

from __future__ import annotations

import argparse
import gc
import os
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from yori.hardware.backend import Backend, JointCommand
from yori.hardware.bear.backend import BearBackend, nodes_from_description
from yori.hardware.bear.plant import RigidJointPlant

BUDGET_S = 1e-3


def _plant(kind: str, names: list[str]) -> Backend:
    if kind == "mujoco":
        from yori.hardware.sim import MujocoBackend

        return MujocoBackend()
    return RigidJointPlant(names, inertia=0.05)


def _timed_handle(robot: Any, spent: list[float]) -> None:
    """Wrap the emulator's frame handler so its time is measured (and left out of the driver)."""
    inner = robot.handle

    def handle(frame: Any, on_bus: Any = None) -> Any:
        t0 = time.perf_counter()
        out = inner(frame, on_bus)
        spent[0] += time.perf_counter() - t0
        return out

    robot.handle = handle


def _controllers(gravity: bool) -> Callable[[Any], JointCommand]:
    """The executor's per-tick compute: stiff ID on all joints, impedance on the left arm
    (without gravity for the rigid plant, which has none: the cost is the same)."""
    from yori.control.inverse_dynamics import InverseDynamicsController
    from yori.control.profile import ControlProfile
    from yori.control.reference import Reference
    from yori.control.safety import SafetyGuard
    from yori.robot.model import RobotModel

    model = RobotModel.load()
    if not gravity:
        model.model.gravity.linear = np.zeros(3)
    profile = ControlProfile.for_robot(model.description)
    stiff = InverseDynamicsController(model, kp=profile.kp, kd=profile.kd)
    imp = profile.impedance(model, {"left": 600.0})
    guard = SafetyGuard(profile.limits, model.description.joint_names)
    left = list(model.description.chain_indices("left"))[1:]
    q_ref = np.zeros(model.nq)

    def compute(state: Any) -> JointCommand:
        ref = Reference(state.t, q_ref, np.zeros(model.nq), np.zeros(model.nq))
        tau = stiff.compute(state, ref).tau_ff
        tau[left] = imp.compute(state, ref).tau_ff[left]
        command = JointCommand.torque(tau)
        fault = guard.check(state, command, ref)
        if fault is not None:
            raise SystemExit(f"guard tripped during the benchmark: {fault.reason}")
        return command

    return compute


def run(ticks: int, plant_kind: str, stage: str) -> tuple[np.ndarray, np.ndarray]:
    """(total, emulator) seconds per tick for ``stage``: bus | control | log."""
    joints = nodes_from_description()
    names = [j.joint for j in joints]
    compute = _controllers(plant_kind == "mujoco") if stage != "bus" else None
    log: Any = None
    if stage == "log":
        from yori.telemetry.writer import RunLog

        log = RunLog(Path(tempfile.mkdtemp()) / "bench.mcap", names)
        log.__enter__()
    n = len(joints)
    hold = JointCommand.torque(np.zeros(n))
    total, emulator = np.empty(ticks), np.empty(ticks)
    spent = [0.0]
    try:
        with BearBackend(joints=joints, emulate=True, plant=_plant(plant_kind, names)) as robot:
            _timed_handle(robot.robot, spent)
            for k in range(-200, ticks):  # 200 warm-up ticks
                spent[0] = 0.0
                t0 = time.perf_counter()
                state = robot.read_state()
                command = hold if compute is None else compute(state)
                robot.write_command(command)
                if log is not None:
                    log.joint_state(state)
                    log.joint_command(state.t, command, applied=command.tau_ff)
                if k >= 0:
                    total[k] = time.perf_counter() - t0
                    emulator[k] = spent[0]
            faults = robot.faults()
    finally:
        if log is not None:
            log.__exit__(None, None, None)
    if faults:
        raise SystemExit(f"faults during the benchmark: {faults}")
    return total, emulator


def _row(name: str, t: np.ndarray) -> str:
    r = t / BUDGET_S
    return (
        f"| {name} | {np.percentile(r, 50):.3f} | {np.percentile(r, 99):.3f} | {r.max():.2f} "
        f"| {100.0 * np.mean(r < 1.0):.1f} % |"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ticks", type=int, default=5000)
    ap.add_argument("--plant", choices=("rigid", "mujoco"), default="rigid")
    ap.add_argument("--no-gc", action="store_true", help="disable the garbage collector")
    args = ap.parse_args()
    if args.no_gc:
        gc.disable()
    bus_total, bus_emulator = run(args.ticks, args.plant, "bus")
    control_total, control_emulator = run(args.ticks, args.plant, "control")
    log_total, log_emulator = run(args.ticks, args.plant, "log")
    print(
        f"BEAR bus tick budget (1 ms): 11 actuators, 3 buses, plant={args.plant}, "
        f"gc={'off' if args.no_gc else 'on'}, {os.cpu_count()} CPUs, "
        f"load average {os.getloadavg()[0]:.2f}, {args.ticks} ticks"
    )
    print("| per tick | median / budget | p99 / budget | max / budget | ticks under 1 ms |")
    print("|---|---|---|---|---|")
    print(_row("driver", bus_total - bus_emulator))
    print(_row("driver + emulator", bus_total))
    print(_row("driver + controllers + guard", control_total - control_emulator))
    print(_row("driver + controllers + guard + logging", log_total - log_emulator))
    print(_row("all of it + emulator", log_total))


if __name__ == "__main__":
    main()
