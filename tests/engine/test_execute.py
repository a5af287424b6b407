"""The executor end to end: a recipe really runs in MuJoCo and leaves a complete MCAP log."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from yori.cli import main
from yori.exceptions import EXIT_INFEASIBLE
from yori.robot.description import load_description

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_warmup_executes_and_its_log_reads_back(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yori.telemetry.reader import read_log

    log = tmp_path / "warmup.mcap"
    code = main(["execute", str(ROOT / "recipes" / "warmup.yaml"), "--record", str(log), "--quiet"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "completed" in out
    data = read_log(log)
    kinds = [e.kind for e in data.events]
    assert kinds[0] == "run_started" and kinds[-1] == "run_finished"
    started = [e for e in data.events if e.kind == "step_started"]
    succeeded = [e for e in data.events if e.kind == "step_succeeded"]
    assert len(started) == len(succeeded) >= 7
    assert not [e for e in data.events if e.kind in ("step_failed", "fault", "safe_stop")]
    desc = load_description()
    q = np.asarray(data.joints.q)
    t = np.asarray(data.joints.t)
    assert q.shape[1] == 11 and t[-1] > 3.0
    assert np.median(np.diff(t)) == pytest.approx(0.001)  # 1 kHz while moving (waits skip ahead)
    assert np.all(q >= desc.lower - 1e-3) and np.all(q <= desc.upper + 1e-3)
    # the arms really moved: right shoulder pitch reached the "ready" pose and came home
    i = desc.joint_index("right_shoulder_pitch")
    assert q[:, i].min() < -0.3 and abs(q[-1, i]) < 0.05
    assert (tmp_path / "warmup.report.json").is_file()


@pytest.mark.slow
def test_infeasible_dish_is_refused_before_anything_moves(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A dish with an unreachable target: execute must refuse it before moving, not start."""
    log = tmp_path / "unreachable.mcap"
    recipe = ROOT / "tests" / "engine" / "recipes" / "unreachable_frame.yaml"
    code = main(["execute", str(recipe), "--record", str(log)])
    err = capsys.readouterr().err
    assert code == EXIT_INFEASIBLE
    assert "error[K001]" in err and "cannot reach" in err and "nothing moved" in err
    assert not log.exists()  # nothing ran


@pytest.mark.slow
def test_video_renders_the_run_offscreen(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ffmpeg = pytest.importorskip("imageio_ffmpeg").get_ffmpeg_exe()
    video = tmp_path / "warmup.mp4"
    # a fresh process, as a user runs it: the GL platform is chosen when MuJoCo is first imported
    cmd = [sys.executable, "-m", "yori.cli", "execute", str(ROOT / "recipes" / "warmup.yaml")]
    cmd += ["--record", str(tmp_path / "w.mcap"), "--video", str(video), "--quiet"]
    env = {k: v for k, v in os.environ.items() if k != "MUJOCO_GL"}
    run = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    assert run.returncode == 0, run.stderr
    raw = subprocess.run(
        [
            ffmpeg,
            "-loglevel",
            "error",
            "-i",
            str(video),
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-",
        ],
        capture_output=True,
        check=True,
    ).stdout
    frames = np.frombuffer(raw, dtype=np.uint8).reshape(-1, 480, 640, 3)
    # ~30 frames per simulated second of motion (the 1 s wait is fast-forwarded: no frames)
    assert 50 < frames.shape[0] < 120
    assert frames.std() > 10  # not a blank picture
    moved = max(np.abs(f.astype(float) - frames[0].astype(float)).mean() for f in frames[::5])
    assert moved > 1.0  # the arms move in the picture (start and end poses are both home)


def test_video_must_be_mp4(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = ["execute", str(ROOT / "recipes" / "warmup.yaml"), "--video", str(tmp_path / "a.avi")]
    assert main(args) == 2
    assert "MP4" in capsys.readouterr().err
