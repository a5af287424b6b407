"""The broken-recipe corpus: every file names its expected error code and position.

Each ``broken/*.yaml`` starts with ``# expect: CODE LINE:COL [FILE]``; the generated cases
below cover inputs that cannot live in the repository as text (binary, 10 MB, encodings).
Every case must exit with 2, report that code at that place first, and print no traceback.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from yori.cli import main

BROKEN = Path(__file__).parent / "broken"
CASES = sorted(BROKEN.glob("*.yaml"))

_BOMB = "yori: 1\nkind: recipe\nname: bomb\na: &a [1,2,3,4,5,6,7,8,9]\n" + "".join(
    f"{c}: &{c} [{','.join('*' + p for _ in range(9))}]\n"
    for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)
GENERATED: dict[str, tuple[bytes, str, int, int]] = {
    "binary_junk": (b"yori: 1\nkind: recipe\n\x00\x01\x02\xff\xfe", "L003", 3, 4),
    "not_utf8": (b"yori: 1\nkind: recipe\nname: caf\xe9\n", "L003", 3, 10),
    "utf16": ("yori: 1\n".encode("utf-16"), "L003", 1, 1),
    "ten_megabytes": (b"yori: 1\n" + b"#" * (10 * 1024 * 1024), "L002", 0, 0),
    "alias_bomb": (_BOMB.encode(), "L008", 9, 4),
    "control_char": (b"yori: 1\nkind: recipe\nname: a\x07b\n", "L003", 3, 8),
}


def _validate(path: Path, capsys: pytest.CaptureFixture[str]) -> tuple[int, dict, str]:
    code = main(["validate", str(path), "--level", "static", "--format", "json"])
    out, err = capsys.readouterr()
    return code, json.loads(out), err


def _expectation(path: Path) -> tuple[str, int, int, str]:
    head = path.read_text(encoding="utf-8").splitlines()[0].split()
    assert head[:2] == ["#", "expect:"], f"{path.name}: first line must be '# expect: ...'"
    line, col = (int(x) for x in head[3].split(":"))
    file = head[4] if len(head) > 4 else path.name
    return head[2], line, col, file


def test_corpus_is_large_enough() -> None:
    assert len(CASES) + len(GENERATED) >= 30
    codes = {_expectation(p)[0] for p in CASES} | {c[1] for c in GENERATED.values()}
    assert len(codes) >= 25  # the corpus exercises most codes, not one code thirty times


@pytest.mark.parametrize("path", CASES, ids=lambda p: p.stem)
def test_broken_file(
    path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(BROKEN)
    monkeypatch.delenv("YORI_PATH", raising=False)
    code, expected_line, expected_col, file = _expectation(path)
    exit_code, report, err = _validate(Path(path.name), capsys)
    assert exit_code == 2
    assert "Traceback" not in err
    first = report["files"][0]["diagnostics"][0]
    assert (first["code"], first["line"], first["col"]) == (code, expected_line, expected_col)
    assert first["file"] == file
    assert first["message"]


@pytest.mark.parametrize("name", sorted(GENERATED))
def test_generated_input(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data, code, line, col = GENERATED[name]
    path = tmp_path / f"{name}.yaml"
    path.write_bytes(data)
    exit_code, report, err = _validate(path, capsys)
    assert exit_code == 2
    assert "Traceback" not in err
    first = report["files"][0]["diagnostics"][0]
    assert (first["code"], first["line"], first["col"]) == (code, line, col)


def test_missing_file_is_invalid_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    exit_code, report, _err = _validate(tmp_path / "absent.yaml", capsys)
    assert exit_code == 2
    assert report["files"][0]["diagnostics"][0]["code"] == "L001"


def test_real_process_prints_no_traceback() -> None:
    files = [str(BROKEN / n) for n in ("python_tag.yaml", "include_cycle.yaml", "typo_key.yaml")]
    proc = subprocess.run(
        [sys.executable, "-m", "yori.cli", "validate", *files, "--level", "static"],
        capture_output=True,
        text=True,
        cwd=BROKEN,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr + proc.stdout
    lines = [ln for ln in proc.stdout.splitlines() if "error[" in ln]
    assert [ln.split("error[")[1][:4] for ln in lines] == ["L006", "R007", "S001"]
    assert proc.stdout.rstrip().splitlines()[-1].startswith("3 files checked: 0 ok, 3 invalid")
