"""The built wheel, installed with no extras into a fresh virtual environment outside the
repository, validates and executes a dish: the kitchen layouts, the motion library and the
robot/kitchen models are package data, and the core dependency set imports (pinocchio's
native libraries included). The dish comes from the wheel itself (``yori-cli recipes copy``).

No ``[all]`` install here: it pulls PyTorch, OMPL, OR-Tools, placo and MuJoCo's extras (several
GB, minutes of downloads and unpacking per run), far beyond the few minutes a CI test may take;
the development environment CI builds is that install, and the whole suite runs in it."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(cmd: list[str], cwd: Path, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    # nothing of the development checkout may leak in (PYTHONPATH would show its egg-info)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=env)


@pytest.mark.slow
def test_plain_wheel_install_executes_a_dish(tmp_path: Path) -> None:
    dist = tmp_path / "dist"
    built = _run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(dist), str(ROOT)],
        tmp_path,
    )
    assert built.returncode == 0, built.stderr
    (wheel,) = dist.glob("yori-*.whl")
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    bin_dir = env_dir / ("Scripts" if sys.platform == "win32" else "bin")
    installed = _run([str(bin_dir / "python"), "-m", "pip", "install", "-q", str(wheel)], tmp_path)
    assert installed.returncode == 0, installed.stderr[-3000:]

    work = tmp_path / "work"  # outside the repository: only the installed package is there
    work.mkdir()
    cli = str(bin_dir / "yori-cli")
    listed = _run([cli, "recipes", "list"], work)
    assert listed.returncode == 0 and "steak_frites" in listed.stdout, listed.stderr
    copied = _run([cli, "recipes", "copy", "warmup", "."], work)
    assert copied.returncode == 0, copied.stderr
    assert (work / "warmup.yaml").read_bytes() == (ROOT / "recipes" / "warmup.yaml").read_bytes()
    checked = _run([cli, "validate", "warmup.yaml", "--level", "dynamic"], work)
    assert checked.returncode == 0, checked.stdout + checked.stderr
    ran = _run([cli, "execute", "warmup.yaml", "--record", "warmup.mcap", "--quiet"], work)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    report = json.loads((work / "warmup.report.json").read_text())
    assert report["status"] == "completed"
    assert (work / "warmup.mcap").stat().st_size > 10_000
    info = _run([cli, "log", "info", "warmup.mcap", "--json"], work)
    assert info.returncode == 0, info.stderr
    topics = {c["topic"] for c in json.loads(info.stdout)["channels"]}
    assert {"/scene", "/tf", "/joint_states/block"} <= topics  # foxglove-sdk is a core dependency
