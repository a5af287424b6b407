"""``yori-cli kitchen``: info, frames, generate."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from yori.cli import main
from yori.kitchen import KitchenLayout


def test_info_json_lists_every_module(
    capsys: pytest.CaptureFixture[str], layout: KitchenLayout
) -> None:
    assert main(["kitchen", "info", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {m["name"] for m in data["modules"]} == set(layout.appliances())
    assert {m["bus_id"] for m in data["modules"]} == {m.bus_id for m in layout.module_specs}


def test_frames_json_has_sites_and_positive_margins(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["kitchen", "frames", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {"deep_fryer.basket_mount", "box.grasp"} <= {r["name"] for r in rows}
    assert all(r["site"] == r["name"].replace(".", "__") for r in rows)
    assert min(r["reach_margin"] for r in rows) > 0.0


def test_generate_writes_both_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["kitchen", "generate", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "cell.xml").is_file() and (tmp_path / "scene.xml").is_file()


def test_bad_layout_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("yori: 1\nkind: kitchen\nname: x\nring: {radius: 0.7, count: 4}\nmodules: 3\n")
    assert main(["kitchen", "info", "--layout", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:5:" in err and "modules" in err and "Traceback" not in err
