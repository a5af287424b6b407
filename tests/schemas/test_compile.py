"""Compiling recipes into plan trees: substitution, motions, policies, parallel, checks."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from yori.engine.compiler.compile import compile_file, compile_or_raise
from yori.engine.compiler.plan import Parallel, Sequence, SkillCall
from yori.engine.validation.checks import validate_files
from yori.engine.validation.static_checks import static_checks
from yori.schemas.diagnostics import DiagnosticsError
from yori.schemas.world import WorldIndex
from yori.skills.params import ApplianceParams, TossParams

from .conftest import HEADER

Writer = Callable[[str, str], Path]

MOTION = """yori: 1
kind: motion
name: shake
params:
  arm: {}
  cycles: {default: 3}
steps:
  - toss: {arm: "${arm}", object: fry_basket, amplitude: 2 cm, frequency: "${freq}",
           cycles: "${cycles}"}
"""


def test_substitution_keeps_types_and_units(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        "yori: 1\nkind: recipe\nname: t\nparams: {temp: 180 degC, n: 4}\nsteps:\n"
        "  - appliance: {device: deep_fryer, command: heat, setpoint: '${temp}'}\n"
        "  - tool_change: {arm: left, tool: fry_basket}\n"
        "  - toss: {arm: left, object: fry_basket, amplitude: 4 cm, frequency: 2 Hz,"
        " cycles: '${n}'}\n",
    )
    plan = compile_or_raise(path, world=world)
    calls = list(plan.skill_calls())
    assert isinstance(calls[0].params, ApplianceParams)
    assert calls[0].params.args == {"setpoint": pytest.approx(453.15)}
    toss = calls[2].params
    assert isinstance(toss, TossParams)
    assert (toss.cycles, toss.amplitude, toss.frequency) == (4, pytest.approx(0.04), 2.0)
    assert calls[2].pos.line == 8 and calls[2].pos.col == 5


def test_use_with_expands_with_positions(write: Writer, world: WorldIndex) -> None:
    write("motions/shake.yaml", MOTION.replace('"${freq}"', "2 Hz"))
    path = write(
        "r.yaml",
        HEADER + "  - tool_change: {arm: left, tool: fry_basket}\n"
        "  - use: motions/shake.yaml\n    with: {arm: left}\n    retry: 2\n    timeout: 1 min\n",
    )
    plan = compile_or_raise(path, world=world)
    seq = plan.root.steps[1]
    assert isinstance(seq, Sequence) and seq.origin == "shake"
    assert (seq.policy.retry, seq.policy.timeout) == (2, 60.0)
    assert dict(seq.args) == {"arm": "left", "cycles": 3}
    call = seq.steps[0]
    assert isinstance(call, SkillCall) and call.arms == ("left",)
    assert call.pos.file.endswith("shake.yaml") and call.pos.line == 8
    assert [p.line for p in call.via] == [6]


def test_undeclared_placeholder_in_motion(write: Writer, world: WorldIndex) -> None:
    write("motions/shake.yaml", MOTION)
    path = write(
        "r.yaml",
        HEADER + "  - tool_change: {arm: left, tool: fry_basket}\n"
        "  - use: motions/shake.yaml\n    with: {arm: left}\n",
    )
    result = compile_file(path, world=world)
    assert [d.code for d in result.errors] == ["R008"]
    assert result.errors[0].position.file.endswith("shake.yaml")
    assert "via" not in result.errors[0].message
    assert "expanded from here" in result.errors[0].format()


def test_parallel_and_on_failure_structure(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        HEADER + "  - parallel:\n"
        "      left: [{tool_change: {arm: left, tool: fry_basket}}]\n"
        "      right: [{move: {arm: right, pose: ready}}]\n"
        "    on_failure:\n      - move: {arm: left, pose: home}\n",
    )
    plan = compile_or_raise(path, world=world)
    par = plan.root.steps[0]
    assert isinstance(par, Parallel)
    assert [arm for arm, _ in par.branches] == ["left", "right"]
    assert par.policy.on_failure is not None
    assert [c.skill for c in par.skill_calls()] == ["tool_change", "move", "move"]
    assert par.total_claims().arms == {"left", "right"}


def test_parallel_tool_state_merges_branches(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        HEADER + "  - parallel:\n"
        "      left: [{tool_change: {arm: left, tool: induction_pan}}]\n"
        "      right: [{tool_change: {arm: right, tool: squeegee}}]\n"
        "  - sweep: {pan_arm: left, squeegee_arm: right, pan: induction_pan, squeegee: squeegee}\n",
    )
    assert static_checks(compile_or_raise(path, world=world)) == []


def test_sweep_needs_both_tools(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        HEADER + "  - tool_change: {arm: left, tool: induction_pan}\n"
        "  - sweep: {pan_arm: left, squeegee_arm: right, pan: induction_pan, squeegee: squeegee}\n",
    )
    found = static_checks(compile_or_raise(path, world=world))
    assert [(d.code, d.position.line) for d in found] == [("C002", 6)]
    assert "right arm does not hold 'squeegee'" in found[0].message


def test_grasp_with_tongs_then_release(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        HEADER + "  - tool_change: {arm: right, tool: tongs}\n"
        "  - grasp: {arm: right, object: steak, tool: tongs}\n"
        "  - release: {arm: right, object: steak, at: cooktop.pan_mount}\n"
        "  - grasp: {arm: left, object: steak}\n"
        "  - grasp: {arm: right, object: plate_1, tool: tongs}\n",
    )
    assert static_checks(compile_or_raise(path, world=world)) == []


def test_payload_default_from_kitchen(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        HEADER + "  - tool_change: {arm: left, tool: fry_basket}\n"
        "  - transport: {arm: left, object: fry_basket, to: deep_fryer.basket_mount}\n",
    )
    call = list(compile_or_raise(path, world=world).skill_calls())[1]
    assert call.params.payload == 0.6  # type: ignore[attr-defined]


def test_compile_or_raise_lists_every_error(write: Writer, world: WorldIndex) -> None:
    path = write(
        "r.yaml",
        HEADER + "  - move: {arm: left, pose: hom}\n  - grasp: {arm: left, object: stek}\n",
    )
    with pytest.raises(DiagnosticsError) as info:
        compile_or_raise(path, world=world)
    assert [d.code for d in info.value.diagnostics] == ["S004", "R002"]
    assert info.value.exit_code == 2
    assert "did you mean 'home'" in str(info.value)


def test_levels_above_static_are_reported_unavailable(
    write: Writer, world: WorldIndex, monkeypatch: pytest.MonkeyPatch
) -> None:
    from yori.engine.validation import checks

    monkeypatch.setattr(checks, "_LEVELS", {"static": checks._LEVELS["static"]})
    monkeypatch.setattr(checks, "PROVIDERS", {})
    path = write("r.yaml", HEADER + "  - move: {arm: left, pose: home}\n")
    report = validate_files([path], level="dynamic", world=world)
    assert report.ok and report.exit_code == 0
    assert report.files[0].levels_run == ("static",)
    assert report.files[0].levels_unavailable == ("kinematic", "dynamic")
    assert "not available yet: kinematic, dynamic" in report.summary()
