"""Operator fault drills: every documented ``--inject`` fault and SIGINT/SIGTERM/SIGHUP.

Each drill runs ``yori-cli execute recipes/warmup.yaml --backend bear --emulate`` in its own
process, as an operator would, and is then audited (:func:`yori.telemetry.audit.audit_run`):
the exit code, damping then torque off on every bus, the log readable with its status and
reason, and the report beside it matching the log. Prints one row per drill; exits 1 if any
drill did not end as it must.

Usage::

    PYTHONPATH=src python benchmarks/fault_drills.py [--out DIR] [--recipe FILE]
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from yori.exceptions import EXIT_FAULT, EXIT_INTERRUPTED, EXIT_TERMINATED
from yori.telemetry.audit import audit_run
from yori.telemetry.reader import read_log

ROOT = Path(__file__).resolve().parents[1]
DRILLS: list[tuple[str, list[str], signal.Signals | None, int, str]] = [
    ("silent:4@0.5", ["--inject", "silent:4@0.5"], None, EXIT_FAULT, "faulted"),
    ("drop:0.3", ["--inject", "drop:0.3"], None, EXIT_FAULT, "faulted"),
    ("busoff@5", ["--inject", "busoff@5"], None, EXIT_FAULT, "faulted"),
    ("SIGINT", [], signal.SIGINT, EXIT_INTERRUPTED, "interrupted"),
    ("SIGTERM", [], signal.SIGTERM, EXIT_TERMINATED, "terminated"),
    ("SIGHUP", [], signal.SIGHUP, EXIT_TERMINATED, "terminated"),
]


def _started(part: Path) -> bool:
    try:
        return part.exists() and any(e.kind.value == "step_started" for e in read_log(part).events)
    except Exception:  # a prefix that ends mid-record: look again
        return False


def run_drill(
    name: str, extra: list[str], sig: signal.Signals | None, recipe: Path, out: Path
) -> tuple[int, float]:
    """Run one drill; returns (exit code, wall seconds)."""
    log = out / f"{name.replace(':', '_').replace('@', '_')}.mcap"
    cmd = [sys.executable, "-m", "yori.cli", "execute", str(recipe), "--backend", "bear"]
    cmd += ["--emulate", "--quiet", "--record", str(log), *extra]
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if sig is not None:
        part = log.with_name(log.name + ".part")
        deadline = time.monotonic() + 120.0
        while proc.poll() is None and time.monotonic() < deadline and not _started(part):
            time.sleep(0.05)
        proc.send_signal(sig)
    _, err = proc.communicate(timeout=300)
    if "Traceback" in err:
        print(err, file=sys.stderr)
    return proc.returncode, time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", type=Path, help="folder for the logs (default: a temp folder)")
    parser.add_argument("--recipe", type=Path, default=ROOT / "recipes" / "warmup.yaml")
    args = parser.parse_args(argv)
    out = args.out or Path(tempfile.mkdtemp(prefix="yori-drills-"))
    out.mkdir(parents=True, exist_ok=True)
    env_path = str(ROOT / "src")
    os.environ["PYTHONPATH"] = os.pathsep.join(
        p for p in (env_path, os.environ.get("PYTHONPATH", "")) if p
    )
    print(
        f"{'drill':14s} {'exit':>4s} {'want':>4s} {'status':12s} {'buses off':9s} "
        f"{'wall s':>6s}  verdict / reason"
    )
    failed = 0
    for name, extra, sig, want_code, want_status in DRILLS:
        code, wall = run_drill(name, extra, sig, args.recipe, out)
        log = out / f"{name.replace(':', '_').replace('@', '_')}.mcap"
        audit = audit_run(log)
        problems = list(audit.problems)
        if code != want_code:
            problems.append(f"exit {code}, expected {want_code}")
        if audit.status != want_status:
            problems.append(f"status {audit.status!r}, expected {want_status!r}")
        off = sum(b.get("trail", [])[-2:] == ["damping", "disabled"] for b in audit.buses.values())
        verdict = "ok" if not problems else "FAIL: " + "; ".join(problems)
        failed += bool(problems)
        print(
            f"{name:14s} {code:4d} {want_code:4d} {audit.status:12s} "
            f"{off}/{len(audit.buses):<7d} {wall:6.1f}  {verdict} / {audit.reason}"
        )
    print(f"logs in {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
