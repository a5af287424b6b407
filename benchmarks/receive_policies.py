"""Receive policies compared (seed chapter 5, Table 5.1): MPC, Diffusion Policy, LPT.

Usage::

    python benchmarks/receive_policies.py [--throws 10] [--policies mpc,diffusion,lpt]

Held-out throws -- not the skill's seeded ones and not the demonstrations': catch points drawn
in the 10 cm envelope with other seeds, horizontal speed 2.0-3.0 m/s, sink 1.0-2.0 m/s,
flight 0.5-0.7 s, and box masses of 0.2 and 0.6 kg (the kitchen's box is 0.2 kg; the
demonstrations' boxes weigh 0.15-0.45 kg empty, 1.15-1.45 kg loaded) -- each thrown at the
catching arm in the MuJoCo cell and executed by the 1 kHz executor. Per policy: catches, the
catching arm's peak and RMS joint torque (commanded, from the throw to 0.5 s after it), the
peak impact force on the box (``m |dv/dt - g|`` over 0.2 s after the latch) and the timings of
Table 5.1: one replan + 1 action (MPC: the intercept search; diffusion: one DDIM chunk; LPT:
the Langevin replan + one transformer step) and 300 actions in a row, beside the seed's.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
RECIPE = ROOT / "tests" / "engine" / "recipes" / "receive_catch_zone.yaml"
SEED_TIMES = {"lpt": (0.0536, 6.2274), "diffusion": (None, 7.8756)}
"""Noh, Table 5.1: replan + 1 action, 300 actions (s)."""


def throws(n: int) -> list[dict[str, Any]]:
    rng = np.random.default_rng(2024)
    return [
        {
            "seed": 1000 + i,
            "speed": float(rng.uniform(2.0, 3.0)),
            "sink": float(rng.uniform(1.0, 2.0)),
            "flight": float(rng.uniform(0.5, 0.7)),
            "mass": (0.2, 0.6)[i % 2],
        }
        for i in range(n)
    ]


def _recipe(tmp: Path, mass: float) -> Path:
    shutil.copytree(RECIPE.parent / "kitchens", tmp / "kitchens", dirs_exist_ok=True)
    k = tmp / "kitchens" / "catch_cell.yaml"
    text = k.read_text().replace(
        "{name: box, type: box, mass: 0.2,", f"{{name: box, type: box, mass: {mass},"
    )
    k.write_text(text)
    out = tmp / "receive.yaml"
    out.write_text(RECIPE.read_text())
    return out


def run(policy: str, throw: dict[str, Any], tmp: Path) -> dict[str, Any]:
    from yori.engine.cell import Cell, make_skill
    from yori.engine.runtime.executor import Executor
    from yori.hardware.sim import MujocoBackend, SimOptions
    from yori.skills.builtin.receive import Receive, catch_offset, plan_throw
    from yori.world.appliances import CellAppliances

    class HeldOut(Receive):
        def throw(self, ctx: Any) -> Any:
            p = self.params
            c = ctx.frame(p.catch_zone)[:3, 3] + catch_offset(float(p.radius), throw["seed"])
            return plan_throw(
                c, ctx.world_T_body[:2, 3], throw["flight"], throw["speed"], throw["sink"]
            )

    cell = Cell.from_recipe(_recipe(tmp, throw["mass"]))

    def factory(call: Any) -> Any:
        if call.skill != "receive":
            return make_skill(call)
        return HeldOut(call.params.model_copy(update={"policy": policy}), seed=throw["seed"])

    backend = MujocoBackend(SimOptions(scene=cell.scene()))
    backend.connect()
    trace: list[tuple[float, np.ndarray, np.ndarray]] = []
    write = backend.write_command
    arm = [
        cell.robot.joint_names.index(f"right_{j}")
        for j in ("shoulder_yaw", "shoulder_pitch", "elbow", "wrist_pitch", "wrist_roll")
    ]

    def recording(command: Any) -> None:
        write(command)
        trace.append(
            (
                float(backend.data.time),
                backend.object_pose("box")[:3, 3].copy(),
                np.asarray(command.tau_ff)[arm].copy(),
            )
        )

    backend.write_command = recording  # type: ignore[method-assign]
    try:
        ex = Executor(
            cell.plan.root, cell.context(), backend, factory, appliances=CellAppliances(cell.layout)
        )
        result = ex.run()
    finally:
        backend.close()
    ev = {e["name"].split()[0]: e["t"] for e in ex.events if e["kind"] == "action"}
    row: dict[str, Any] = {
        "caught": result.status == "completed",
        "reason": result.reason,
        "peak": np.nan,
        "rms": np.nan,
        "force": np.nan,
    }
    if trace and "throw" in ev:
        t = np.array([x[0] for x in trace])
        tau = np.array([x[2] for x in trace])
        w = (t >= ev["throw"]) & (t <= ev["throw"] + throw["flight"] + 0.5)
        row["peak"] = float(np.abs(tau[w]).max())
        row["rms"] = float(np.sqrt(np.mean(tau[w] ** 2)))
        if "attach" in ev:
            p = np.array([x[1] for x in trace])
            v = np.gradient(p, t, axis=0)
            a = np.gradient(v, t, axis=0)
            win = (t >= ev["attach"] - 0.002) & (t <= ev["attach"] + 0.2)
            row["force"] = float(
                (throw["mass"] * np.linalg.norm(a[win] - [0, 0, -9.81], axis=1)).max()
            )
    return row


def timings(policy: str) -> tuple[float, float]:
    """(replan + 1 action, 300 actions) wall times, s."""
    from yori.engine.cell import Cell
    from yori.skills.builtin.receive import Receive, _ready_pose, plan_intercept

    if policy == "mpc":  # the intercept search from the ready pose (the MPC's replan)
        cell = Cell.from_recipe(RECIPE)
        ctx = cell.context()
        call = cell.plan.root.steps[0]  # type: ignore[attr-defined]
        flight = Receive(call.params, seed=0).throw(ctx)
        q_ready = _ready_pose(ctx, "right", flight, np.zeros(cell.robot.nq))
        assert q_ready is not None
        t0 = time.perf_counter()
        for _ in range(5):
            plan_intercept(ctx, "right", flight, q_ready, 0.06)
        return (time.perf_counter() - t0) / 5, float("nan")
    from yori.learning.receive.episodes import OBS_DIM
    from yori.learning.receive.runtime import make_runner
    from yori.learning.receive.weights_io import shipped

    pol = shipped(policy)
    runner = make_runner(pol, 0)
    obs = pol.norm.obs_mean + np.zeros(OBS_DIM)
    runner.reset()
    runner.act(obs)  # the initial plan
    one = []
    for _ in range(16):
        t0 = time.perf_counter()
        runner.act(obs)
        one.append(time.perf_counter() - t0)
    runner.reset()
    each = []
    t0 = time.perf_counter()
    for _ in range(300):
        t1 = time.perf_counter()
        runner.act(obs)
        each.append(time.perf_counter() - t1)
    many = time.perf_counter() - t0
    if policy == "diffusion":  # replans once per EXEC_STEPS actions: the slow call
        return float(np.max(one)), many
    # LPT replans every action; its cost grows with the context, so the figure is the median
    # once the context window is full (the 96 actions before it are cheaper)
    from yori.learning.receive.lpt import CONTEXT

    return float(np.median(each[CONTEXT:])), many


def main() -> None:
    import torch

    torch.set_num_threads(1)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--throws", type=int, default=10)
    ap.add_argument("--policies", default="mpc,diffusion,lpt")
    ap.add_argument(
        "--timings-only", action="store_true", help="only the Table 5.1 timings (no throws)"
    )
    args = ap.parse_args()
    if args.timings_only:
        print("| policy | replan + 1 action s (Hz) | 300 actions s | seed (Table 5.1) |")
        print("|---|---|---|---|")
        for policy in args.policies.split(","):
            one, many = timings(policy)
            seed = SEED_TIMES.get(policy, (None, None))
            seed_txt = ", ".join(f"{x} s" for x in seed if x is not None) or "-"
            print(f"| {policy} | {one:.4f} ({1 / one:.0f}) | {many:.2f} | {seed_txt} |")
        return
    cases = throws(args.throws)
    print(
        "| policy | caught | peak torque N m | RMS torque N m | impact force N | replan + 1 action s (Hz) | 300 actions s | seed (Table 5.1) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as d:
        for policy in args.policies.split(","):
            rows = [run(policy, c, Path(d)) for c in cases]
            for c, r in zip(cases, rows, strict=True):
                if not r["caught"]:
                    print(f"<!-- {policy} throw {c['seed']}: {r['reason'][:90]} -->")
            ok = [r for r in rows if r["caught"]]
            med = {
                k: float(np.median([r[k] for r in ok])) if ok else float("nan")
                for k in ("peak", "rms", "force")
            }
            one, many = timings(policy)
            seed = SEED_TIMES.get(policy, (None, None))
            seed_txt = ", ".join(f"{x} s" for x in seed if x is not None) or "-"
            print(
                f"| {policy} | {len(ok)}/{len(rows)} | {med['peak']:.1f} | {med['rms']:.2f} | "
                f"{med['force']:.1f} | {one:.4f} ({1 / one:.0f}) | {many:.2f} | {seed_txt} |"
            )


if __name__ == "__main__":
    main()
