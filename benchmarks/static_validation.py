"""Static validation speed: every shipped recipe and motion, cold and warm.

Usage::

    python benchmarks/static_validation.py [--repeat 5]

"cold" is the first validation in a fresh process (imports, kitchen layout parsing and the
pydantic schema builds included); "warm" repeats it in the same process (the kitchen index is
cached by path and mtime). Prints a table; the acceptance budget is 2 s for all files together.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _files() -> list[Path]:
    recipes = sorted((ROOT / "recipes").glob("*.yaml"))
    motions = sorted((ROOT / "src" / "yori" / "data" / "motions").glob("*.yaml"))
    return recipes + motions


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    files = _files()
    code = (
        "import time, sys; t = time.perf_counter();"
        "from pathlib import Path; from yori.engine.validation.checks import validate_files;"
        f"r = validate_files([Path(p) for p in {[str(f) for f in files]!r}], level='static');"
        "print(time.perf_counter() - t, r.exit_code)"
    )
    cold = []
    for _ in range(args.repeat):
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, check=True
        ).stdout.split()
        if out[1] != "0":
            raise SystemExit("a shipped file failed validation")
        cold.append(float(out[0]))

    from yori.engine.validation.checks import validate_files

    validate_files(files, level="static")
    warm = []
    per_file: dict[str, list[float]] = {}
    for _ in range(args.repeat):
        start = time.perf_counter()
        report = validate_files(files, level="static")
        warm.append(time.perf_counter() - start)
        for f in report.files:
            per_file.setdefault(f.path, []).append(f.seconds)
    print(f"{'case':44s} {'median s':>9s} {'min s':>8s}")
    print(
        f"{'cold process, all ' + str(len(files)) + ' files (incl. imports)':44s} "
        f"{statistics.median(cold):9.3f} {min(cold):8.3f}"
    )
    print(f"{'warm, all files':44s} {statistics.median(warm):9.3f} {min(warm):8.3f}")
    for path, times in per_file.items():
        if "/recipes/" in f"/{path}":
            print(
                f"{'  warm ' + Path(path).name:44s} {statistics.median(times):9.3f} "
                f"{min(times):8.3f}"
            )


if __name__ == "__main__":
    main()
