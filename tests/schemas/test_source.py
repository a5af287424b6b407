"""The positioned safe YAML loader."""

from __future__ import annotations

from pathlib import Path

import pytest

from yori.schemas.diagnostics import Position
from yori.schemas.source import MAX_BYTES, SourceError, load_source, parse_text


def test_positions_of_every_node() -> None:
    node = parse_text("a: 1\nb:\n  - x\n  - {c: no}\n", "f.yaml")
    assert node.value["a"].pos == Position("f.yaml", 1, 4)
    assert node.value["a"].key_pos == Position("f.yaml", 1, 1)
    item = node.value["b"].value[1]
    assert item.pos == Position("f.yaml", 4, 5)
    assert item.value["c"].pos == Position("f.yaml", 4, 9)


def test_yaml_1_2_scalars() -> None:
    data = parse_text(
        "a: no\nb: on\nc: true\nd: ~\ne: '3'\nf: 0x10\ng: 1.5e3\nh: 2024-01-01\n", "f"
    )
    assert data.to_python() == {
        "a": "no",
        "b": "on",
        "c": True,
        "d": None,
        "e": "3",
        "f": 16,
        "g": 1500.0,
        "h": "2024-01-01",
    }


@pytest.mark.parametrize(
    ("text", "code"),
    [
        ("a: !!python/object:os.system x\n", "L006"),
        ("a: !!binary aGk=\n", "L006"),
        ("a: !!set {x}\n", "L006"),
        ("a: 1\na: 2\n", "L009"),
        ("- 1\n", "L010"),
        ("# only a comment\n", "L004"),
        ("a: &x [*x]\n", "L007"),
        ("a: 1\n---\nb: 2\n", "L005"),
        ("? [a]\n: 1\n", "S003"),
        ("a: !!int nope\n", "S003"),
    ],
)
def test_rejections(text: str, code: str) -> None:
    with pytest.raises(SourceError) as info:
        parse_text(text, "f.yaml")
    assert info.value.diagnostics[0].code == code


def test_size_limit_checked_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "big.yaml"
    path.write_bytes(b"a: 1\n" + b" " * MAX_BYTES)
    with pytest.raises(SourceError) as info:
        load_source(path)
    assert info.value.diagnostics[0].code == "L002"


def test_utf8_bom_is_accepted(tmp_path: Path) -> None:
    path = tmp_path / "bom.yaml"
    path.write_bytes(b"\xef\xbb\xbfa: 1\n")
    assert load_source(path).to_python() == {"a": 1}
