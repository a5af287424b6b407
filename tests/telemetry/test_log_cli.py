"""`yori-cli log info|plot` through yori.cli.main."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_INVALID

from .synthetic import TICKS, SyntheticRun

PNG = b"\x89PNG\r\n\x1a\n"


def test_info_json(synthetic_run: SyntheticRun, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["log", "info", str(synthetic_run.path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "cancelled" and out["complete"] is True
    assert out["duration"] == pytest.approx((TICKS - 1) * 1e-3)
    channels = {c["topic"]: c for c in out["channels"]}
    assert channels["/joint_states/block"]["messages"] == TICKS  # samples, in blocks
    assert channels["/joint_states/block"]["rate_hz"] == pytest.approx(1000.0)
    assert channels["/joint_states"]["rate_hz"] == pytest.approx(50.0)  # JSON, for plots
    assert channels["/left/tool_pose"]["rate_hz"] == pytest.approx(100.0)
    assert channels["/run"]["rate_hz"] is None
    steps = {s["id"]: s for s in out["steps"]}
    assert {k: v["outcome"] for k, v in steps.items()} == {
        "s1": "succeeded",
        "s2": "succeeded",
        "s3": "cancelled",
    }
    assert steps["s2"]["duration"] == pytest.approx(0.5) and steps["s2"]["retries"] == 1
    (fault,) = out["faults"]
    assert fault["t"] == pytest.approx(0.7)
    assert (fault["joint"], fault["code"]) == ("right_elbow", "overheat")
    assert fault["reason"] == "winding over temperature"
    assert out["limits"] == {"checked": True, "reason": None, "violations": []}
    assert out["recipe"] == "recipes/synthetic.yaml" and out["backend"] == "sim"


def test_info_text(synthetic_run: SyntheticRun, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["log", "info", str(synthetic_run.path)]) == 0
    out = capsys.readouterr().out
    assert out.splitlines()[0].endswith(": cancelled, 1.499 s")
    assert "/joint_states/block" in out and "1000.0 Hz" in out
    assert "flip" in out and "(attempts 2, retries 1)" in out
    assert "cancelled by the user" in out
    assert "right_elbow  overheat: winding over temperature" in out
    assert "every joint stayed within its limits" in out


def test_info_on_a_killed_writers_file(
    synthetic_run: SyntheticRun, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    cut = tmp_path / "cut.mcap"
    data = synthetic_run.path.read_bytes()
    cut.write_bytes(data[: len(data) // 2])
    assert main(["log", "info", str(cut), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["complete"] is False and out["status"] == "incomplete"
    assert "truncated" in out["error"]
    assert 0 < {c["topic"]: c for c in out["channels"]}["/joint_states"]["messages"] < TICKS


def test_info_bad_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "notes.mcap"
    bad.write_text("not a log\n")
    assert main(["log", "info", str(bad)]) == EXIT_INVALID
    assert "not an MCAP file" in capsys.readouterr().err
    assert main(["log", "info", str(tmp_path / "missing.mcap")]) == EXIT_INVALID
    assert "cannot read the run log" in capsys.readouterr().err


def test_plot_writes_one_png_per_step(
    synthetic_run: SyntheticRun, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out_dir = tmp_path / "plots"
    assert main(["log", "plot", str(synthetic_run.path), "--out", str(out_dir), "--dpi", "40"]) == 0
    printed = capsys.readouterr().out.split()
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == ["01_s1.png", "02_s2.png", "03_s3.png", "run.png"]
    assert sorted(Path(p).name for p in printed) == names
    for p in out_dir.iterdir():
        assert p.read_bytes()[:8] == PNG and p.stat().st_size > 2000


def test_plot_default_folder_is_beside_the_log(
    synthetic_run: SyntheticRun, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    log = tmp_path / "run1.mcap"
    log.write_bytes(synthetic_run.path.read_bytes())
    assert main(["log", "plot", str(log), "--dpi", "30"]) == 0
    assert (tmp_path / "run1_plots" / "run.png").read_bytes()[:8] == PNG
    capsys.readouterr()
