"""Validation speed of the shipped dishes: static + kinematic + dynamic, per recipe and level.

Usage::

    python benchmarks/validate_dishes.py [--repeat 3] [FILE ...]

Default files: ``recipes/*.yaml``. First the whole batch as a user runs it, ``yori-cli validate
FILES --level dynamic`` in a fresh process (imports included), ``--repeat`` times: its wall and
CPU time. Then one in-process run with every level timed (``compile`` is parsing and expansion,
``kinematic`` includes planning every step, which ``dynamic`` reuses). Issue 7's budget: the
whole batch under 10 s. The machine is shared: CPU time is the steadier figure.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _child_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _batch(files: list[Path], repeat: int) -> tuple[list[float], list[float], int]:
    """Wall and CPU seconds of ``yori-cli validate FILES --level dynamic``, and its exit code."""
    cmd = [sys.executable, "-m", "yori.cli", "validate", *map(str, files), "--level", "dynamic"]
    walls, cpus, code = [], [], 0
    for _ in range(repeat):
        cpu0, start = _child_cpu(), time.perf_counter()
        code = subprocess.run(cmd, cwd=ROOT, capture_output=True, check=False).returncode
        walls.append(time.perf_counter() - start)
        cpus.append(_child_cpu() - cpu0)
    return walls, cpus, code


def _timed_levels(seconds: dict[str, dict[str, float]]) -> None:
    """Re-register the static/kinematic/dynamic checks so each records its time per file."""
    from yori.engine.validation import checks
    from yori.engine.validation.checks import CheckContext, register_level

    checks._load_providers(("kinematic", "dynamic"))
    for level in ("static", "kinematic", "dynamic"):
        inner = checks._LEVELS[level]

        def timed(
            ctx: CheckContext, _inner: Callable[[CheckContext], Iterable] = inner, _level=level
        ) -> list:  # type: ignore[type-arg]
            start = time.perf_counter()
            out = list(_inner(ctx))
            seconds.setdefault(ctx.path, {})[_level] = time.perf_counter() - start
            return out

        register_level(level, timed, replace=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("files", nargs="*", type=Path)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    files = args.files or sorted((ROOT / "recipes").glob("*.yaml"))
    files = [f.resolve().relative_to(ROOT) if f.is_absolute() else f for f in files]

    walls, cpus, code = _batch(files, args.repeat)
    print(f"yori-cli validate {len(files)} files --level dynamic (fresh process, exit {code}):")
    print(
        f"  wall min {min(walls):.2f} s, median {statistics.median(walls):.2f} s; "
        f"cpu min {min(cpus):.2f} s, median {statistics.median(cpus):.2f} s "
        f"({args.repeat} runs)\n"
    )

    import os

    os.chdir(ROOT)
    start_cpu, start = time.process_time(), time.perf_counter()
    from yori.engine.validation.checks import validate_files

    seconds: dict[str, dict[str, float]] = {}
    _timed_levels(seconds)
    report = validate_files(files, level="dynamic")
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    print("| recipe | result | compile s | static s | kinematic s | dynamic s | total s |")
    print("|---|---|---|---|---|---|---|")
    for f in report.files:
        lv = seconds.get(f.path, {})
        compile_s = f.seconds - sum(lv.values())
        cells = [f"{lv[k]:.2f}" if k in lv else "-" for k in ("static", "kinematic", "dynamic")]
        result = "ok" if f.ok else f"{len(f.errors)} errors ({f.levels_run[-1]})"
        print(f"| {f.path} | {result} | {compile_s:.2f} | {' | '.join(cells)} | {f.seconds:.2f} |")
    print(f"| in-process batch (imports included) | | | | | | {wall:.2f} (cpu {cpu:.2f}) |")


if __name__ == "__main__":
    main()
