"""Every module of ``src/yori`` runs in ``validate``/``execute`` or is documented as reached
otherwise (docs/architecture.md, "What runs, and what is library").

A fresh process validates the shipped dishes (static -> dynamic), a few test recipes that ask
for what the dishes do not (``timing: toppra | jerk_time``, ``controller: mpc``), the warm-up at
every level (physics included), and executes the warm-up in MuJoCo and over the emulated BEAR
buses; then it lists the ``yori`` modules it imported. A module that is neither imported there
nor named in the table is code that nothing runs and nothing documents.
"""

from __future__ import annotations

import fnmatch
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "yori"

_RUNS = [
    ["validate", "--level", "dynamic", "--jobs", "1"]
    + [f"recipes/{d}.yaml" for d in ("brownie", "steak_frites", "tomato_penne_pasta")]
    + ["recipes/spicy_fried_chicken.yaml", "recipes/receive_box.yaml"],
    ["validate", "--level", "dynamic", "--jobs", "1"]
    + [f"tests/engine/recipes/{r}.yaml" for r in ("timing_toppra", "timing_jerk_time", "mpc_move")],
    ["validate", "recipes/warmup.yaml"],
    ["execute", "recipes/warmup.yaml", "--record", "{tmp}/sim.mcap", "--quiet"],
    ["execute", "tests/engine/recipes/mpc_move.yaml", "--record", "{tmp}/mpc.mcap", "--quiet"],
    ["execute", "recipes/warmup.yaml", "--backend", "bear", "--emulate"]
    + ["--record", "{tmp}/bear.mcap", "--quiet"],
]

_SCRIPT = """
import json, sys
from yori.cli import main
runs, out = json.loads(sys.argv[1]), sys.argv[2]
codes = [main(args) for args in runs]
mods = sorted(m for m in sys.modules if m == "yori" or m.startswith("yori."))
open(out, "w").write(json.dumps({"codes": codes, "modules": mods}))
"""


def _all_modules() -> set[str]:
    out = set()
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC.parent).with_suffix("")
        out.add(".".join(rel.parts).removesuffix(".__init__"))
    return out


def documented() -> list[str]:
    """The module names and patterns in the first column of the architecture doc's table."""
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    section = text.split("## What runs, and what is library", 1)[1].split("\n## ", 1)[0]
    rows = [line.split("|")[1] for line in section.splitlines() if line.startswith("| `")]
    return [name for row in rows for name in re.findall(r"`(yori[\w.*]*)`", row)]


def test_every_documented_pattern_names_an_existing_module() -> None:
    modules = _all_modules()
    patterns = documented()
    assert len(patterns) >= 20
    for pattern in patterns:
        assert any(fnmatch.fnmatchcase(m, pattern) for m in modules), pattern


@pytest.mark.slow
def test_every_module_runs_or_is_documented(tmp_path: Path) -> None:
    runs = [[a.replace("{tmp}", str(tmp_path)) for a in args] for args in _RUNS]
    out = tmp_path / "modules.json"
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    done = subprocess.run(
        [sys.executable, "-c", _SCRIPT, json.dumps(runs), str(out)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert done.returncode == 0, done.stderr[-3000:]
    result = json.loads(out.read_text())
    assert result["codes"] == [0] * len(runs), done.stdout[-3000:] + done.stderr[-3000:]
    used = set(result["modules"])
    patterns = documented()
    dark = sorted(
        m for m in _all_modules() - used if not any(fnmatch.fnmatchcase(m, p) for p in patterns)
    )
    assert dark == [], f"neither run by validate/execute nor in docs/architecture.md: {dark}"
    # the table's claim: the ordinary path reaches the engine, planning, control and BEAR driver
    for module in (
        "yori.engine.runtime.executor",
        "yori.planning.toppra_line",
        "yori.control.mpc_condensed",
        "yori.hardware.bear.driver",
        "yori.world.collision",
    ):
        assert module in used, module
