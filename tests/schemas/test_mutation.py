"""Property test: mutated recipes give a validation result or a clean error, never a crash."""

from __future__ import annotations

import json
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from yori.engine.validation.checks import validate_files
from yori.schemas.world import WorldIndex

ROOT = Path(__file__).resolve().parents[2]
SEED = (ROOT / "recipes" / "steak_frites.yaml").read_text(encoding="utf-8")
WORLD = WorldIndex(
    frames=frozenset({"shelf.slot_1", "deep_fryer.basket_mount"}),
    objects=frozenset({"fries", "steak"}),
    tools=frozenset({"fry_basket", "tongs"}),
    appliances={"deep_fryer": "deep_fryer", "cooktop": "induction_cooktop"},
)
TOKENS = [
    "{",
    "}",
    "[",
    "]",
    ":",
    "- ",
    "&a ",
    "*a",
    "!!python/object:x ",
    "${",
    "}",
    "\t",
    "\x00",
    "'",
    '"',
    "#",
    "\n",
    "  ",
    "yori: 2",
    "kind: motion",
    "use: ../x.yaml",
    "parallel:",
]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    text = SEED
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["insert", "delete", "replace_line", "swap"]))
        pos = draw(st.integers(0, len(text)))
        if op == "insert":
            text = text[:pos] + draw(st.sampled_from(TOKENS) | st.text(max_size=5)) + text[pos:]
        elif op == "delete":
            text = text[:pos] + text[pos + draw(st.integers(1, 40)) :]
        elif op == "replace_line":
            lines = text.splitlines()
            i = draw(st.integers(0, max(0, len(lines) - 1)))
            lines[i] = draw(st.sampled_from(TOKENS) | st.text(max_size=30))
            text = "\n".join(lines)
        else:
            lines = text.splitlines()
            i, j = draw(st.integers(0, len(lines) - 1)), draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
            text = "\n".join(lines)
    return text


@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(text=mutated())
def test_mutations_never_crash(text: str, tmp_path_factory: object) -> None:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "mutant.yaml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        report = validate_files([path], level="static", world=WORLD)
    file = report.files[0]
    assert report.exit_code in (0, 2)
    assert file.ok == (report.exit_code == 0)
    for diag in file.diagnostics:
        assert diag.code[0] in "LSURC" and diag.message
        json.dumps(diag.to_json())
