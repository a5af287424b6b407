"""``yori-cli plan``: the expanded tree (text, JSON, DOT, SVG) with positions and estimates."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest
import yaml

from yori.cli import main
from yori.exceptions import EXIT_INVALID, EXIT_MISSING_EXTRA, EXIT_OK

ROOT = Path(__file__).resolve().parents[2]
WARMUP = ROOT / "recipes" / "warmup.yaml"
RECIPES = Path(__file__).resolve().parent / "recipes"

SYMBOLS = {"[-]": "sequence", "/_/": "parallel", "-->": "skill"}


def _expected_nodes(path: Path) -> list[tuple[str, str, int, int]]:
    """(node kind, skill key, line, col) in depth-first order, read with PyYAML's node marks.

    The root is the ``steps`` list; a ``parallel`` step has one sequence per arm.
    """
    doc = yaml.compose(path.read_text(encoding="utf-8"))
    steps = next(v for k, v in doc.value if k.value == "steps")
    out = [("sequence", "", steps.start_mark.line + 1, steps.start_mark.column + 1)]

    def walk(seq: yaml.SequenceNode) -> None:
        for step in seq.value:
            key, value = step.value[0]
            pos = (step.start_mark.line + 1, step.start_mark.column + 1)
            if key.value == "parallel":
                out.append(("parallel", "", *pos))
                for _arm, branch in value.value:
                    out.append(
                        ("sequence", "", branch.start_mark.line + 1, branch.start_mark.column + 1)
                    )
                    walk(branch)
            else:
                out.append(("skill", key.value, *pos))

    walk(steps)
    return out


def _tree_lines(text: str) -> list[tuple[str, str, int, int]]:
    rows = []
    for line in text.splitlines()[1:]:
        m = re.search(r"(\[-\]|/_/|-->) (.*)", line)
        assert m is not None, line
        parts = m.group(2).split("  ")
        where = next(p for p in parts if re.fullmatch(r".+:\d+:\d+", p))
        _file, ln, col = where.rsplit(":", 2)
        kind = SYMBOLS[m.group(1)]
        rows.append((kind, parts[1] if kind == "skill" else "", int(ln), int(col)))
    return rows


def test_warmup_tree_has_every_node_in_order_with_positions(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["plan", str(WARMUP), "--no-estimate"]) == EXIT_OK
    out = capsys.readouterr().out
    expected = _expected_nodes(WARMUP)
    assert len(expected) == 10
    assert _tree_lines(out) == expected
    lines = out.splitlines()
    assert lines[0].startswith("warmup (recipe")
    heat = next(ln for ln in lines if "preheat fryer" in ln)
    assert "appliance(device=deep_fryer, command=heat" in heat
    assert "claims: appliance deep_fryer" in heat
    # box drawing: the branch moves are nested two levels below the root
    assert sum(1 for ln in lines if ln.startswith("│   │   └── --> move")) == 1
    assert "~" not in out  # no estimates asked for


def _estimates(out: str) -> dict[int, float]:
    found = {}
    for line in out.splitlines()[1:]:
        m = re.search(r":(\d+):\d+  ~([0-9.]+) s", line)
        if m:
            found[int(m.group(1))] = float(m.group(2))
    return found


def test_warmup_estimates_add_up_along_the_critical_path(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["plan", str(WARMUP)]) == EXIT_OK
    out = capsys.readouterr().out
    est = _estimates(out)
    assert est[19] == pytest.approx(1.0)  # wait: {duration: 1 s}
    assert est[10] == pytest.approx(0.05, abs=0.006)  # appliance commands hold 50 ms
    waist = float(re.search(r"waist ([0-9.]+) s", out).group(1))  # type: ignore[union-attr]
    assert est[13] == pytest.approx(waist + max(est[15], est[17]), abs=0.011)
    root = float(re.search(r"planned ([0-9.]+) s", out.splitlines()[0]).group(1))  # type: ignore[union-attr]
    assert root == pytest.approx(est[10] + est[12] + est[13] + est[19] + est[20], abs=0.03)
    assert "INFEASIBLE" not in out


def test_infeasible_step_is_marked_and_the_command_still_succeeds(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = RECIPES / "plan_infeasible.yaml"
    assert main(["plan", str(path), "--json"]) == EXIT_OK
    data = json.loads(capsys.readouterr().out)
    assert data["infeasible_steps"] == 1
    calls = []

    def walk(node: dict) -> None:  # type: ignore[type-arg]
        if "skill" in node:
            calls.append(node)
        for child in node["children"]:
            walk(child)

    walk(data["root"])
    bad = [c for c in calls if c.get("feasible") is False]
    assert [c["label"] for c in bad] == ["reach too far"]
    assert "cannot reach" in bad[0]["error"]
    assert bad[0]["pos"].endswith(":9:5")
    assert main(["plan", str(path)]) == EXIT_OK
    assert (
        "INFEASIBLE: right arm cannot reach move to cooktop.out_of_reach" in capsys.readouterr().out
    )


def test_dot_has_one_node_per_plan_node_and_tree_edges(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    dot = tmp_path / "warmup.dot"
    assert main(["plan", str(WARMUP), "--dot", str(dot), "--no-estimate"]) == EXIT_OK
    capsys.readouterr()
    text = dot.read_text(encoding="utf-8")
    stripped = re.sub(r'"(\\.|[^"\\])*"', '""', text)  # braces inside labels do not count
    depth = 0
    for ch in stripped:
        depth += {"{": 1, "}": -1}.get(ch, 0)
        assert depth >= 0
    assert depth == 0 and stripped.strip().startswith("digraph")
    nodes = re.findall(r"^\s*(n\d+) \[label=", text, re.M)
    edges = re.findall(r"^\s*(n\d+) -> (n\d+)", text, re.M)
    expected = _expected_nodes(WARMUP)
    assert len(nodes) == len(set(nodes)) == len(expected)
    assert len(edges) == len(expected) - 1
    children = [c for _p, c in edges]
    assert len(set(children)) == len(children) and "n0" not in children  # a tree rooted at n0
    assert set(children) | {"n0"} == set(nodes)
    labels = re.findall(r'label="((?:\\.|[^"\\])*)"', text)
    lines = [int(re.search(r"warmup\.yaml:(\d+):\d+", lab).group(1)) for lab in labels]  # type: ignore[union-attr]
    assert lines == [ln for _k, _s, ln, _c in expected]


def test_svg_without_graphviz_exits_5_naming_it_and_writes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    svg, dot = tmp_path / "w.svg", tmp_path / "w.dot"
    code = main(["plan", str(WARMUP), "--svg", str(svg), "--dot", str(dot)])
    captured = capsys.readouterr()
    assert code == EXIT_MISSING_EXTRA
    assert "Graphviz" in captured.err and "apt-get install graphviz" in captured.err
    assert captured.out == "" and not svg.exists() and not dot.exists()


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz 'dot' is not installed")
def test_svg_with_graphviz(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    svg = tmp_path / "w.svg"
    assert main(["plan", str(WARMUP), "--svg", str(svg), "--no-estimate"]) == EXIT_OK
    text = svg.read_text(encoding="utf-8")
    assert "<svg" in text and text.count('class="node"') == 10


def test_invalid_recipe_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "yori: 1\nkind: recipe\nname: bad\nkitchen: kitchens/yori_cell.yaml\n"
        "steps:\n  - move: {arm: left, to: deep_fryer.basket_mont}\n",
        encoding="utf-8",
    )
    assert main(["plan", str(bad)]) == EXIT_INVALID
    assert "R001" in capsys.readouterr().err
