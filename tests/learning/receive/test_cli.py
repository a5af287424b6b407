"""``yori-cli demo`` and ``yori-cli policy`` end to end (short runs: the plumbing)."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_INVALID, EXIT_OK


def test_demo_generate_and_show(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "demos.npz"
    assert main(["demo", "generate", "--out", str(out), "--trials", "1", "--seed", "2"]) == EXIT_OK
    assert "20 demonstrations" in capsys.readouterr().out
    assert main(["demo", "show", str(out)]) == EXIT_OK
    table = capsys.readouterr().out
    assert "| impact-mitigating | yes | 5 |" in table and "| direct | no | 5 |" in table


def test_policy_train_and_eval(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("torch")
    demos = tmp_path / "demos.npz"
    assert main(["demo", "generate", "--out", str(demos), "--trials", "1"]) == EXIT_OK
    pol = tmp_path / "p.pt"
    args = ["policy", "train", "--kind", "diffusion", "--demos", str(demos), "--steps", "5"]
    assert main([*args, "--out", str(pol)]) == EXIT_OK
    assert "diffusion: 20 demonstrations, 5 steps" in capsys.readouterr().out
    assert main(["policy", "eval", str(pol), "--trials", "1"]) == EXIT_OK
    assert "caught" in capsys.readouterr().out


def test_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["demo", "show", str(tmp_path / "none.npz")]) == EXIT_INVALID
    assert "no demonstration file" in capsys.readouterr().err
    (tmp_path / "x.pt").write_bytes(b"not a policy")
    pytest.importorskip("torch")
    assert main(["policy", "eval", str(tmp_path / "x.pt")]) == EXIT_INVALID
    assert "is not a receive policy file" in capsys.readouterr().err
    assert main(["demo", "generate", "--out", str(tmp_path / "d.npz"), "--trials", "0"]) == 2


def test_extract_without_the_pose_extra_exits_5(tmp_path: Path) -> None:
    import importlib.util

    if importlib.util.find_spec("mediapipe") is not None:
        pytest.skip("mediapipe is installed (test_detect.py runs the detector)")
    (tmp_path / "f").mkdir()
    assert main(["demo", "extract", str(tmp_path / "f"), "--out", str(tmp_path / "k.npz")]) == 5
