"""``yori-cli bear`` against the in-process emulator (``--emulate``)."""

from __future__ import annotations

import json

import pytest

from yori.cli import main
from yori.commands.bear import parse_ids
from yori.exceptions import InvalidInputError


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    code = main(["bear", *argv, "--emulate"])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_parse_ids() -> None:
    assert parse_ids("1-3,7") == [1, 2, 3, 7]
    for bad in ("x", "300", "3-1x"):
        with pytest.raises(InvalidInputError):
            parse_ids(bad)


def test_scan_table_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "scan", "--ids", "1-20")
    lines = out.splitlines()
    assert code == 0 and lines[0].split() == ["id", "firmware", "layout", "error", "answers"]
    assert [int(line.split()[0]) for line in lines[1:]] == list(range(1, 12))
    code, out, _ = run(capsys, "scan", "--ids", "5,6", "--json")
    assert json.loads(out) == [
        {"id": i, "firmware": "1.2.0", "layout": 1, "error": "0x80", "answers": 1} for i in (5, 6)
    ]


def test_scan_nothing_is_exit_4(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "scan", "--ids", "30-40")
    assert code == 4 and "no BEAR answered" in err


def test_ping_missing_id(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run(capsys, "ping", "--ids", "2,12", "--json")
    assert code == 4 and json.loads(out) == [
        {"id": 2, "status": "ok"},
        {"id": 12, "status": "missing"},
    ]
    assert "[12]" in err


def test_read(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "read", "--ids", "3", "temp_limit_high", "goal_current", "--json")
    assert code == 0
    assert json.loads(out) == [
        {"id": 3, "register": "temp_limit_high", "value": 100.0, "unit": "degC"},
        {"id": 3, "register": "goal_iq", "value": 0.0, "unit": "A"},
    ]


def test_write_applied_and_refused(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "write", "--ids", "2", "limit_i_max", "12.5")
    assert code == 0 and out.splitlines()[1].split() == ["2", "limit_i_max", "12.5", "12.5", "True"]
    code, out, err = run(capsys, "write", "--ids", "2", "goal_iq", "50")  # over limit: ignored
    assert code == 4 and "not applied" in err and "False" in out


def test_unknown_register_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "read", "--ids", "2", "goal_positon")
    assert code == 2 and "did you mean 'goal_position'" in err


def test_save_and_monitor(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "save", "--ids", "4")
    assert code == 0 and out.splitlines()[1].split() == ["4", "True"]
    code, out, _ = run(capsys, "monitor", "--ids", "2,3", "--count", "2", "--period", "0", "--json")
    assert code == 0
    blocks = out.replace("]\n[", "]\n\n[").split("\n\n")
    samples = [json.loads(b) for b in blocks]
    assert [[r["sample"] for r in s] for s in samples] == [[0, 0], [1, 1]]
    assert samples[0][0]["winding_temperature"] == 25.0 and samples[0][0]["input_voltage"] == 48.0
