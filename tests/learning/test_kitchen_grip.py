"""Friction-aware grasping in the kitchen: SMDRA materials on kitchen objects, the friction-
limited hold in the MuJoCo backend, the grasp's estimate, and the physics level's P007."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.validation.checks import validate_files
from yori.exceptions import EXIT_INFEASIBLE, EXIT_OK
from yori.hardware.backend import FrictionGrip, JointCommand
from yori.hardware.sim import MujocoBackend, SimOptions
from yori.hardware.sim.grip import SLIP_DEBOUNCE_S
from yori.kitchen import default_layout_path, load_default_layout, load_layout
from yori.kitchen.errors import KitchenLayoutError
from yori.kitchen.paths import scene_path
from yori.kitchen.specs import Material, smdra_table

RECIPES = Path(__file__).resolve().parent / "recipes"
G = 9.81


def test_an_smdra_material_sets_friction_and_colour_from_the_table() -> None:
    table = smdra_table()
    assert set(table) == {
        "cardboard", "carpet", "concrete", "grass", "rubber", "sand", "stainless_steel", "wood"
    }  # fmt: skip
    m = Material.model_validate({"smdra": "stainless steel"})
    assert m.smdra == "stainless_steel" and m.name == "stainless_steel"
    assert m.friction == table["stainless_steel"][0] and m.rgb == table["stainless_steel"][1]
    steak = load_default_layout().body("steak")
    assert steak is not None and steak.material.smdra == "rubber"
    assert steak.material.friction == pytest.approx(0.4674)
    explicit = Material.model_validate({"name": "ceramic", "friction": 0.5})
    assert explicit.smdra is None and explicit.rgb is None and explicit.friction == 0.5


def test_unknown_smdra_names_are_a_layout_error_listing_the_valid_ones(tmp_path: Path) -> None:
    text = default_layout_path().read_text().replace("smdra: rubber", "smdra: beef")
    (tmp_path / "k.yaml").write_text(text)
    with pytest.raises(KitchenLayoutError) as err:
        load_layout(tmp_path / "k.yaml")
    message = str(err.value)
    line = next(i for i, s in enumerate(text.splitlines(), 1) if "smdra: beef" in s)
    assert f"k.yaml:{line}:" in message and "unknown SMDRA material 'beef'" in message
    assert "cardboard, carpet, concrete, grass, rubber, sand, stainless_steel, wood" in message
    both = default_layout_path().read_text().replace("smdra: rubber", "smdra: rubber, friction: 1")
    (tmp_path / "k.yaml").write_text(both)
    with pytest.raises(KitchenLayoutError, match="not both"):
        load_layout(tmp_path / "k.yaml")


def _hang(force_share: float) -> tuple[MujocoBackend, float]:
    """The steak lifted into the air and latched to the still left arm with a grip of
    ``force_share`` times the squeeze its weight in the finger faces needs; returns the backend
    (after 0.2 s) and that squeeze."""
    sim = MujocoBackend(SimOptions(scene=scene_path()))
    sim.connect()
    home = sim.object_pose("steak")[:3, 3]
    sim.throw("steak", home + np.array([0.0, 0.0, 0.3]), np.zeros(3))
    sim.set_state(np.zeros(sim.n))
    closing = sim.site_pose("left_tcp")[:3, 1]
    face = 0.25 * G * float(np.linalg.norm(np.array([0, 0, 1.0]) - closing[2] * closing))
    assert face > 1.0  # the weight lies mostly in the finger faces in this pose
    needed = face / (2.0 * 0.4674)
    sim.attach("left", "steak", FrictionGrip(force_share * needed, 0.4674 / force_share))
    q0 = sim.true_state()[0]
    hold = JointCommand(tau_ff=np.zeros(sim.n), q=q0, dq=np.zeros(sim.n),
                        kp=np.full(sim.n, 400.0), kd=np.full(sim.n, 20.0))  # fmt: skip
    for _ in range(200):
        sim.write_command(hold)
    return sim, needed


def test_the_backend_lets_go_of_an_object_its_grip_cannot_hold() -> None:
    sim, needed = _hang(0.5)
    (slip,) = sim.slips
    assert sim.held("left") is None
    assert slip.body == "steak" and slip.arm == "left" and slip.true_mu == pytest.approx(0.4674)
    assert slip.capacity == pytest.approx(2 * 0.4674 * 0.5 * needed)
    assert slip.load > slip.capacity and slip.t >= SLIP_DEBOUNCE_S
    sim.close()
    sim, _ = _hang(2.0)
    assert sim.slips == () and sim.held("left") == "steak"
    sim.close()


def test_friction_estimate_renders_the_material_once_and_caches_it(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from yori.grasping import estimate

    monkeypatch.setenv("YORI_CACHE", str(tmp_path))
    estimate.material_estimate.cache_clear()
    first = estimate.choose_friction("estimate", "cardboard", 0.2631)
    assert first.source == "estimate" and 0.5 * 0.2631 < first.mu < 1.5 * 0.2631
    assert estimate.cache_path().is_file()
    estimate.material_estimate.cache_clear()
    assert estimate.choose_friction("estimate", "cardboard", 0.2631) == first  # from disk
    assert estimate.choose_friction(0.9, "cardboard", 0.2631).source == "recipe"
    assert estimate.choose_friction("estimate", None, 0.5) == estimate.FrictionChoice(0.5, "table")
    estimate.material_estimate.cache_clear()


@pytest.mark.slow
def test_the_physics_level_passes_a_grip_that_holds_and_fails_one_that_slips() -> None:
    report = validate_files([RECIPES / "grip_holds.yaml"], level="physics")
    (held,) = report.files
    assert report.exit_code == EXIT_OK and held.ok, [d.format() for d in held.errors]
    assert not [d for d in held.diagnostics if d.code == "P007"]
    report = validate_files([RECIPES / "grip_slips.yaml"], level="physics")
    (slipped,) = report.files
    assert report.exit_code == EXIT_INFEASIBLE
    (p007,) = [d for d in slipped.diagnostics if d.code == "P007"]
    assert "steak slipped out of the left grip" in p007.message
    assert "mu 0.467 (true)" in p007.message and "mu 1.400 (used)" in p007.message
    force = 3.0 * 0.25 * G / (2 * 1.4)
    assert f"x {force:.2f} N" in p007.message
    assert p007.position is not None and p007.position.line in (8, 9)  # grasp or transport


@pytest.mark.slow
def test_a_fresh_estimate_renders_in_a_headless_process(tmp_path: Path) -> None:
    """`validate` of a grasp whose material has no cached estimate, in a fresh process with no
    display and no ``MUJOCO_GL`` (as on a server or in CI): the view renders (EGL, chosen by
    ``import yori``) and the estimate is cached; MuJoCo's default GLFW would abort the process."""
    import json
    import os
    import subprocess
    import sys

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY")}
    env["YORI_CACHE"] = str(tmp_path)
    cmd = [sys.executable, "-m", "yori.cli", "validate", str(RECIPES / "grip_holds.yaml")]
    run = subprocess.run(
        [*cmd, "--level", "kinematic", "--jobs", "1"],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
    )
    assert run.returncode == EXIT_OK, run.stdout + run.stderr
    cached = json.loads((tmp_path / "friction_estimates.json").read_text())
    (key,) = cached
    assert key.startswith("rubber|") and 0.05 < cached[key] < 1.0
