"""docs/hardware.md carries the generated appliance catalog tables, in sync with the code."""

from __future__ import annotations

from pathlib import Path

from yori.hardware.appliances.catalog import CATALOG
from yori.hardware.appliances.catalog_doc import BEGIN, END, catalog_markdown

DOC = Path(__file__).resolve().parents[3] / "docs" / "hardware.md"


def test_catalog_tables_in_docs_are_current() -> None:
    text = DOC.read_text(encoding="utf-8")
    start, end = text.index(BEGIN), text.index(END) + len(END) + 1
    assert text[start:end] == catalog_markdown(), (
        "regenerate: python -m yori.hardware.appliances.catalog_doc"
    )


def test_generated_tables_cover_every_command_and_status_field() -> None:
    block = catalog_markdown()
    for name, kind in CATALOG.items():
        assert f"#### `{name}`" in block
        for command in kind.commands:
            assert f"| `{command}` |" in block
        for field in kind.status:
            assert f"| `{field}` |" in block


def test_appliance_section_is_below_the_shared_marker() -> None:
    text = DOC.read_text(encoding="utf-8")
    assert text.index("<!-- appliance bus section below -->") < text.index("## Appliance bus")
