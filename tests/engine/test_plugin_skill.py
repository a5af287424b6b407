"""A third-party skill installed through the ``yori.skills`` entry point runs end to end.

``tests/engine/plugin_stir/`` is a throwaway distribution (a package and its ``.dist-info`` with
the entry point) holding a ``stir`` skill: parameters, places and plan. Nothing outside that
folder knows of it. Put on the path of a fresh ``yori-cli`` process, its recipe passes every
check level (static, kinematic, dynamic, physics in MuJoCo) and executes, and the logged tool
point really circles; without it, the same recipe is refused as an unknown skill.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

PLUGIN = Path(__file__).parent / "plugin_stir"
SRC = Path(__file__).resolve().parents[2] / "src"


def _cli(args: list[str], plugin: Path | None, cwd: Path) -> subprocess.CompletedProcess[str]:
    paths = ([str(plugin)] if plugin else []) + [str(SRC)]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(paths), "MPLBACKEND": "Agg"}
    return subprocess.run(
        [sys.executable, "-m", "yori.cli", *args],
        capture_output=True,
        text=True,
        env=env,
        cwd=cwd,
        timeout=300,
    )


@pytest.fixture(scope="module")
def installed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    site = tmp_path_factory.mktemp("site")
    shutil.copytree(PLUGIN, site, dirs_exist_ok=True)
    return site


@pytest.mark.slow
def test_plugin_skill_passes_every_level(installed: Path) -> None:
    run = _cli(
        ["validate", str(installed / "stir.yaml"), "--level", "all", "--format", "json"],
        installed,
        installed,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    report = json.loads(run.stdout)
    text = json.dumps(report)
    for level in ("static", "kinematic", "dynamic", "physics"):
        assert level in text
    assert '"error"' not in text


@pytest.mark.slow
def test_plugin_skill_executes_and_circles(installed: Path, tmp_path: Path) -> None:
    from yori.telemetry import read_log

    log = tmp_path / "stir.mcap"
    run = _cli(["execute", str(installed / "stir.yaml"), "--record", str(log)], installed, tmp_path)
    assert run.returncode == 0, run.stdout + run.stderr
    report = json.loads(log.with_suffix(".report.json").read_text())
    assert report["status"] == "completed"
    stir = next(s for s in report["steps"] if s["name"] == "stir the pot")
    assert stir["status"] == "success"
    data = read_log(log)
    topic = next(t for t in data.poses if t.startswith("/left"))
    poses = data.poses[topic]
    inside = (poses.t > stir["started"] + 2.0) & (poses.t < stir["finished"])
    xy = poses.position[inside][:, :2]
    centre = xy.mean(axis=0)
    r = np.linalg.norm(xy - centre, axis=1)
    # circles of 3 cm radius: the tool point stays on a ring about its centre
    assert 0.02 < float(np.median(r)) < 0.04
    assert float(np.ptp(xy[:, 0])) > 0.04 and float(np.ptp(xy[:, 1])) > 0.04


def test_without_the_plugin_the_skill_is_unknown(tmp_path: Path) -> None:
    recipe = tmp_path / "stir.yaml"
    shutil.copy(PLUGIN / "stir.yaml", recipe)
    run = _cli(["validate", str(recipe), "--level", "static"], None, tmp_path)
    assert run.returncode == 2
    assert "stir" in run.stdout + run.stderr
