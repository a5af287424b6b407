"""``yori-cli friction train|eval|estimate`` end to end on the SMDRA copy (a short training:
the commands' plumbing, not the model's accuracy, which ``test_friction.py`` checks)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from yori.cli import main
from yori.exceptions import EXIT_INVALID, EXIT_OK
from yori.learning.smdra import available

pytest.importorskip("torch")

DATA = available()
if DATA is None:
    pytest.skip(
        "SMDRA is not here: set YORI_SMDRA to a copy (https://github.com/donghunnoh/SMDRA)",
        allow_module_level=True,
    )


@pytest.fixture(scope="module")
def model(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("friction") / "friction.pt"
    assert main(["friction", "train", "--out", str(path), "--steps", "20"]) == EXIT_OK
    return path


def _carpet_sample() -> tuple[str, list[float], float]:
    assert DATA is not None
    index = json.loads((DATA / "RGBDF.json").read_text())
    names = {im["id"]: im["file_name"] for im in index["images"]}
    ann = next(
        a
        for a in index["annotations"]
        if names[a["image_id"]] == "image_IR_00000005.png" and a["category_id"] == 11
    )
    return names[ann["image_id"]], ann["bbox"], ann["friction_coeff"]["11"]


def test_train_then_eval_print_the_per_material_table(
    model: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    capsys.readouterr()
    assert main(["friction", "eval", str(model)]) == EXIT_OK
    out = capsys.readouterr().out
    for material in ("sand", "rubber", "wood", "carpet"):
        assert f"| {material} |" in out
    assert re.search(r"mean over materials: 0\.\d{3} \(constant 0\.0[89]\d\)", out), out


def test_the_shipped_model_scores_what_its_card_says(capsys: pytest.CaptureFixture[str]) -> None:
    from yori.learning.shipped import shipped_path

    capsys.readouterr()
    assert main(["friction", "eval", str(shipped_path())]) == EXIT_OK
    out = capsys.readouterr().out
    mae = float(re.search(r"mean over materials: ([0-9.]+)", out).group(1))  # type: ignore[union-attr]
    iu = float(re.search(r"mean IU ([0-9.]+)%", out).group(1))  # type: ignore[union-attr]
    assert mae == pytest.approx(0.027, abs=0.0015) and iu == pytest.approx(84.1, abs=0.2), out


def test_estimate_answers_a_coefficient_and_the_grip_force(
    model: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yori.grasping.force_law import level_grip_force

    assert DATA is not None
    name, box, true_mu = _carpet_sample()
    rgb, depth = DATA / name, DATA / name.replace("_IR_", "_DEPTH_")
    box_arg = ",".join(f"{v:g}" for v in box)
    capsys.readouterr()
    args = ["friction", "estimate", str(rgb), str(depth)]
    # the shipped estimator: no model argument, no training
    assert main([*args, "--box", box_arg, "--mass", "0.2"]) == EXIT_OK
    out = capsys.readouterr().out
    mu = float(re.search(r"friction coefficient: ([0-9.]+)", out).group(1))  # type: ignore[union-attr]
    force = float(re.search(r"grip force per finger .*: ([0-9.]+) N", out).group(1))  # type: ignore[union-attr]
    assert mu == pytest.approx(true_mu, abs=0.06)  # carpet 0.160
    assert force == pytest.approx(level_grip_force(0.2, mu), rel=0.01)  # mu printed to 3 places
    # a trained patch model instead
    assert main([*args, "--model", str(model), "--box", box_arg]) == EXIT_OK
    assert 0.0 < float(capsys.readouterr().out.split(":")[1]) < 1.5
    # bad input: exit 2 with the reason, no traceback
    assert main([*args, "--box", "270,10,50,50"]) == EXIT_INVALID
    assert "is not inside the 279 x 279 image" in capsys.readouterr().err
    assert main([*args, "--box", "1,2,3"]) == EXIT_INVALID
    assert main([*args, "--model", str(model)]) == EXIT_INVALID  # a patch model needs a box
    assert "needs --box" in capsys.readouterr().err
    assert main([*args, "--model", str(model.with_name("missing.pt"))]) == EXIT_INVALID
    assert "no model at" in capsys.readouterr().err
