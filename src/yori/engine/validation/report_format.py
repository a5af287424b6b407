"""Render a validation :class:`~yori.engine.validation.checks.Report` as text, JSON or JUnit XML."""

from __future__ import annotations

import json
from xml.etree import ElementTree as ET

from yori.engine.validation.checks import Report
from yori.schemas.diagnostics import CODES, format_capped

__all__ = ["FORMATS", "render"]

FORMATS: tuple[str, ...] = ("text", "json", "junit")


def render(report: Report, fmt: str) -> str:
    """The report in ``fmt`` (one of :data:`FORMATS`)."""
    if fmt == "json":
        return _json(report)
    if fmt == "junit":
        return _junit(report)
    return _text(report)


def _text(report: Report) -> str:
    lines: list[str] = []
    for file in report.files:
        lines += format_capped(file.diagnostics)
        if file.ok:
            run = ", ".join(file.levels_run) or "none"
            lines.append(f"{file.path}: ok ({file.kind}; levels: {run})")
    lines.append(report.summary())
    return "\n".join(lines)


def _json(report: Report) -> str:
    data = {
        "level": report.level,
        "ok": report.ok,
        "exit_code": report.exit_code,
        "summary": report.summary(),
        "files": [
            {
                "path": f.path,
                "kind": f.kind,
                "ok": f.ok,
                "levels_run": list(f.levels_run),
                "levels_unavailable": list(f.levels_unavailable),
                "seconds": round(f.seconds, 6),
                "diagnostics": [d.to_json() for d in f.diagnostics],
            }
            for f in report.files
        ],
    }
    return json.dumps(data, indent=2)


def _junit(report: Report) -> str:
    suite = ET.Element(
        "testsuite",
        name=f"yori-validate-{report.level}",
        tests=str(len(report.files)),
        failures=str(sum(1 for f in report.files if not f.ok)),
        errors="0",
        time=f"{sum(f.seconds for f in report.files):.6f}",
    )
    for file in report.files:
        case = ET.SubElement(
            suite,
            "testcase",
            classname=f"yori.{file.kind or 'file'}",
            name=file.path,
            time=f"{file.seconds:.6f}",
        )
        for diag in file.errors:
            failure = ET.SubElement(
                case, "failure", type=diag.code, message=f"{diag.position}: {diag.message}"
            )
            failure.text = f"{diag.format()}\n({CODES.get(diag.code, '')})"
        if file.levels_unavailable:
            ET.SubElement(
                case, "system-out"
            ).text = f"levels not available yet: {', '.join(file.levels_unavailable)}"
    ET.indent(suite)
    return ET.tostring(suite, encoding="unicode", xml_declaration=True)
