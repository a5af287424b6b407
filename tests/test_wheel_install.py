"""The built wheel, installed into a fresh virtual environment outside the repository.

- Plain install (no extras): it validates and executes a dish: the kitchen layouts, the motion
  library and the robot/kitchen models are package data, and the core dependency set imports
  (pinocchio's native libraries included). The dish comes from the wheel itself (``yori-cli
  recipes copy``).
- ``[all]`` install: downloading PyTorch, OMPL, OR-Tools, placo and the rest (several GB) is far
  beyond a CI test, so the fresh environment borrows the third-party packages already installed
  beside the running interpreter (a ``.pth`` file) -- without the development checkout's
  editable yori -- and the wheel goes in with ``--no-deps``. The test then checks that every
  requirement of ``yori[all]`` is met there and runs, through the installed ``yori-cli``, what
  needs the extras and the package data: the shipped U-Net's friction estimate (torch, an EGL
  render of the shipped texture), the shipped LPT receive policy, ``log render`` (matplotlib,
  protobuf) and ``schedule`` (OR-Tools).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import venv
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(
    cmd: list[str], cwd: Path, timeout: float = 900, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    # nothing of the development checkout may leak in (PYTHONPATH would show its egg-info)
    environ = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    environ.update(env or {})
    return subprocess.run(
        cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, env=environ
    )


def _wheel(tmp_path: Path) -> Path:
    dist = tmp_path / "dist"
    built = _run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(dist), str(ROOT)],
        tmp_path,
    )
    assert built.returncode == 0, built.stderr
    (wheel,) = dist.glob("yori-*.whl")
    return wheel


@pytest.mark.slow
def test_plain_wheel_install_executes_a_dish(tmp_path: Path) -> None:
    wheel = _wheel(tmp_path)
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


_REQUIREMENTS = """
import importlib.metadata as md, json, sys
from packaging.requirements import Requirement

def needed(dist, extras, seen):
    for text in dist.requires or ():
        req = Requirement(text)
        if req.marker is not None and not any(req.marker.evaluate({"extra": e}) for e in extras):
            continue
        if req.name == "yori":  # yori[all] names yori's other extras
            new = set(req.extras) - seen
            seen |= new
            yield from needed(dist, new | {""}, seen)
        else:
            yield req

yori = md.distribution("yori")
missing, checked = [], set()
for req in needed(yori, {"", "all"}, {"all"}):
    checked.add(req.name)
    try:
        version = md.version(req.name)
    except md.PackageNotFoundError:
        missing.append(f"{req} (not installed)")
        continue
    if not req.specifier.contains(version, prereleases=True):
        missing.append(f"{req} (found {version})")
import yori as package
print(json.dumps({"file": package.__file__, "dist": str(yori.locate_file("")),
                  "checked": sorted(checked), "missing": missing}))
"""


def _borrowing_venv(env_dir: Path) -> Path:
    """A fresh virtual environment that sees the running interpreter's third-party packages
    (not its editable yori); its python."""
    import site
    import sysconfig

    venv.create(env_dir, with_pip=False)
    python = env_dir / ("Scripts/python.exe" if sys.platform == "win32" else "bin/python")
    target = Path(
        _run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_path('purelib'))"], env_dir
        ).stdout.strip()
    )
    source = Path(sysconfig.get_path("purelib"))
    assert source in {Path(p) for p in site.getsitepackages()}
    # the borrowed folder goes on sys.path after the new site-packages (the wheel's yori is
    # found first); its .pth files (cmeel's, for pinocchio) run, except the editable yori's
    (target / "00_borrowed_site.pth").write_text(f"{source}\n")
    for pth in source.glob("*.pth"):
        if "yori" not in pth.name.lower():
            (target / pth.name).write_text(pth.read_text())
    return python


@pytest.mark.slow
def test_all_extras_wheel_install_runs_the_extras_and_package_data(tmp_path: Path) -> None:
    """Long because each extra is one CLI call and its check, in one fresh environment."""
    wheel = _wheel(tmp_path)
    env_dir = tmp_path / "venv-all"
    python = _borrowing_venv(env_dir)
    installed = _run(
        [sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "-q",
         str(wheel)],
        tmp_path,
    )  # fmt: skip
    assert installed.returncode == 0, installed.stderr[-3000:]
    work = tmp_path / "work"  # outside the repository: only the installed package is there
    work.mkdir()
    found = _run([str(python), "-c", _REQUIREMENTS], work)
    assert found.returncode == 0, found.stderr[-3000:]
    state = json.loads(found.stdout)
    assert Path(state["file"]).is_relative_to(env_dir), state["file"]  # the wheel's, not ROOT's
    assert Path(state["dist"]).is_relative_to(env_dir), state["dist"]
    assert state["missing"] == [], state["missing"]
    assert {"torch", "ortools", "ompl", "placo", "matplotlib", "protobuf"} <= set(state["checked"])

    cli = str(python.parent / "yori-cli")
    env = {"YORI_CACHE": str(tmp_path / "cache")}  # a cold friction-estimate cache
    # the shipped U-Net estimates the steak's SMDRA rubber from an EGL render of its texture
    (work / "grip.yaml").write_text(
        "yori: 1\nkind: recipe\nname: grip\nkitchen: kitchens/yori_cell.yaml\nsteps:\n"
        "  - grasp: {arm: left, object: steak}\n"
        "  - transport: {arm: left, object: steak, to: induction_pan}\n"
        "  - release: {arm: left, object: steak}\n"
    )
    checked = _run(
        [cli, "validate", "grip.yaml", "--level", "kinematic", "--jobs", "1"], work, env=env
    )
    assert checked.returncode == 0, checked.stdout + checked.stderr
    cached = json.loads((tmp_path / "cache" / "friction_estimates.json").read_text())
    (key,) = cached
    assert key.startswith("rubber|") and 0.05 < cached[key] < 1.0  # the shipped box: 0.173

    # the shipped box catch, with the shipped Latent Plan Transformer planning the catch
    assert _run([cli, "recipes", "copy", "receive_box", "."], work).returncode == 0
    text = (work / "receive_box.yaml").read_text()
    assert "policy: mpc" in text
    (work / "catch.yaml").write_text(text.replace("policy: mpc", "policy: lpt"))
    caught = _run([cli, "validate", "catch.yaml", "--level", "kinematic", "--jobs", "1"], work)
    assert caught.returncode == 0, caught.stdout + caught.stderr

    assert _run([cli, "recipes", "copy", "warmup", "."], work).returncode == 0
    scheduled = _run([cli, "schedule", "warmup.yaml", "--count", "2", "--json"], work)
    assert scheduled.returncode == 0, scheduled.stdout + scheduled.stderr
    plan = json.loads(scheduled.stdout)
    assert plan["status"] == "optimal" and len(plan["orders"]) == 2, plan
    assert 0 < plan["makespan"] < plan["file_order_time"]  # the two orders overlap
    ran = _run([cli, "execute", "warmup.yaml", "--record", "warmup.mcap", "--quiet"], work)
    assert ran.returncode == 0, ran.stdout + ran.stderr
    drawn = _run([cli, "log", "render", "warmup.mcap", "--at", "1", "--out", "cell.png"], work)
    assert drawn.returncode == 0, drawn.stdout + drawn.stderr
    png = (work / "cell.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
