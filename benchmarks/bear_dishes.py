"""The shipped dishes over the emulated BEAR buses: completion, wall time, real-time factor, CPU.

Usage::

    python benchmarks/bear_dishes.py [recipes/brownie.yaml ...]   # default: warm-up + 4 dishes

Each dish runs as ``yori-cli execute <dish> --backend bear --emulate --record <tmp>``: the
kitchen's MuJoCo scene behind the firmware models, the same controllers and guard as the
simulation, idle waits fast-forwarded while the cell is at rest. One dish after another (each
takes minutes); prints a Markdown table. The CPU column is the child process's user + system
time (``resource.getrusage(RUSAGE_CHILDREN)`` around the run): on a shared machine the wall
times are inflated by other jobs, the CPU time is not.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ["warmup", "steak_frites", "tomato_penne_pasta", "spicy_fried_chicken", "brownie"]


def run(recipe: Path, out: Path) -> dict[str, object]:
    log = out / f"{recipe.stem}.mcap"
    cmd = [sys.executable, "-m", "yori.cli", "execute", str(recipe), "--backend", "bear"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    proc = subprocess.run(
        [*cmd, "--emulate", "--record", str(log), "--quiet"], capture_output=True, text=True
    )
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    report = log.with_suffix(".report.json")
    data = json.loads(report.read_text()) if report.exists() else {}
    return {
        "recipe": recipe.stem,
        "exit": proc.returncode,
        "status": data.get("status", "no report"),
        "reason": data.get("reason", proc.stderr.strip()[-200:]),
        "simulated": float(data.get("simulated_s", 0.0)),
        "loop_wall": float(data.get("wall_s", 0.0)),
        "wall": wall,
        "cpu": cpu,
    }


def main() -> None:
    recipes = [Path(a) for a in sys.argv[1:]] or [ROOT / "recipes" / f"{d}.yaml" for d in DEFAULT]
    print(f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at the start")
    print(
        "| recipe | status | simulated (s) | run wall (s) | x real time | process wall (s) "
        "| process CPU (s) | x real time on CPU |"
    )
    print("|---|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for recipe in recipes:
            r = run(recipe, Path(tmp))
            sim, wall = float(r["simulated"]), float(r["loop_wall"])  # type: ignore[arg-type]
            rtf = sim / wall if wall > 0 else 0.0
            cpu = float(r["cpu"])  # type: ignore[arg-type]
            cpu_rtf = sim / cpu if cpu > 0 else 0.0
            status = r["status"] if r["status"] == "completed" else f"{r['status']}: {r['reason']}"
            print(
                f"| {r['recipe']} | {status} | {sim:.1f} | {wall:.1f} | {rtf:.2f} "
                f"| {float(r['wall']):.1f} | {cpu:.1f} | {cpu_rtf:.2f} |",  # type: ignore[arg-type]
                flush=True,
            )


if __name__ == "__main__":
    main()
