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


def _frames_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, dict]:
    assert main(["kitchen", "frames", "--json", *args]) == 0
    return {r["name"]: r for r in json.loads(capsys.readouterr().out)}


def test_frames_name_the_arms_that_reach_by_ik(capsys: pytest.CaptureFixture[str]) -> None:
    """The dispenser (robot's left) is the left arm's, the mixer's pot the right arm's; the
    cooktop in front is both arms'. Each reported exact waist is an IK solution: the DH
    forward kinematics of that branch puts the tool point on the frame, axis along its approach."""
    import math

    import numpy as np

    from yori.kitchen import load_default_layout
    from yori.planning.ik.analytic import solve_analytic
    from yori.planning.ik.limits import TCP_OFFSET
    from yori.robot.dh import fk_dh, model_to_dh

    rows = _frames_json(
        capsys, "spice_dispenser.outlet", "pot.grasp", "cooktop.pan_mount", "shelf."
    )
    assert rows["spice_dispenser.outlet"]["arms"] == ["left"]
    assert rows["spice_dispenser.outlet"]["arms_axis_relaxed"] == ["right"]
    assert rows["pot.grasp"]["arms"] == ["right"]
    assert rows["cooktop.pan_mount"]["arms"] == ["left", "right"]
    assert {n for n in rows if n.startswith("shelf.")} == {f"shelf.slot_{i}" for i in range(1, 5)}
    assert rows["spice_dispenser.outlet"]["description"].startswith("hold a container's base here")
    layout = load_default_layout()
    base = np.eye(4)
    base[:3, 3] = layout.robot.position
    for name in ("spice_dispenser.outlet", "cooktop.pan_mount"):
        T = np.linalg.solve(base, layout.frame(name).matrix())
        for arm in rows[name]["arms"]:
            (waist,) = rows[name]["ik"][arm]["exact_waist_deg"]
            lo, hi = (
                rows[name]["ik"][arm]["waist_deg"][0][0],
                rows[name]["ik"][arm]["waist_deg"][-1][1],
            )
            assert lo - 5.0 <= waist <= hi + 5.0  # the axis-free span holds the exact waist
            ee = T.copy()
            ee[:3, 3] -= TCP_OFFSET * T[:3, 2]
            (branch,) = [
                b
                for b in solve_analytic(arm, ee).feasible
                if abs(math.degrees(b.q[0]) - waist) < 0.1
            ]
            tcp = fk_dh(arm, model_to_dh(branch.q))
            tcp[:3, 3] += TCP_OFFSET * tcp[:3, 2]
            assert tcp[:3, 3] == pytest.approx(T[:3, 3], abs=1e-6)
            assert tcp[:3, 2] == pytest.approx(T[:3, 2], abs=1e-6)


def test_frames_text_prints_descriptions_and_out_of_reach(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A frame 2 m out is out of both arms' reach ("-"); descriptions print under their row."""
    far = tmp_path / "far.yaml"
    far.write_text(
        "yori: 1\nkind: kitchen\nname: far\nring: {radius: 0.7, count: 4}\nmodules:\n"
        "  - {name: table, type: storage_shelf, bus_id: 1, pose: {ring: 0}, size: [0.4, 0.4, 0.8],\n"
        "     frames: [{name: near, kind: slot, position: [0.1, 0.0, 0.8], description: on top},\n"
        "              {name: far, kind: work, position: [1.5, 0.0, 0.8]}]}\n"
    )
    assert main(["kitchen", "frames", "--layout", str(far)]) == 0
    lines = capsys.readouterr().out.splitlines()
    near = next(i for i, line in enumerate(lines) if line.startswith("table.near"))
    assert lines[near + 1].strip() == "on top"
    assert "left+right" in lines[near]
    (far_row,) = [line for line in lines if line.startswith("table.far")]
    assert far_row.split()[-3:] == ["-", "-", "-"]
    assert main(["kitchen", "frames", "--layout", str(far), "table.nowhere"]) == 2
    assert "unknown frame 'table.nowhere'" in capsys.readouterr().err
