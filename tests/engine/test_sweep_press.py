"""The squeegee presses the pan with the force the sweep designs, and validation counts it.

The sweep places the squeegee's tool point so that the held blade's lowest edge is at the pan's
top (``blade_height``), runs the impedance reference ``press_force / stiffness`` below it and
feeds ``press_force`` forward: about twice ``press_force`` in all.
Executed in MuJoCo (the worked two-arm example of docs/recipes.md), the normal contact force
between squeegee and pan is measured every 0.1 s while the squeegee arm is compliant. Before
the blade's height was computed from its geometry the reference lay ~3 cm inside the pan: the
blade pressed with ~11 N instead of 2 N and the pan arm's wrist reached its 10.5 N m limit
(the guard tripped on every backend).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from yori.engine.cell import Cell

ROOT = Path(__file__).resolve().parents[2]
RECIPE = ROOT / "tests" / "engine" / "recipes" / "two_arm_sweep.yaml"


def _contact_normal(backend: object, body: str) -> float:
    """Sum of the normal forces (N) of the contacts that involve ``body``."""
    import mujoco

    m, d = backend.model, backend.data  # type: ignore[attr-defined]
    f6 = np.zeros(6)
    total = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        names = {
            mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g])
            for g in (c.geom1, c.geom2)
        }
        if body in names:
            mujoco.mj_contactForce(m, d, i, f6)
            total += abs(float(f6[0]))  # the contact frame's first axis is the normal
    return total


@pytest.mark.slow
def test_the_squeegee_presses_with_the_asked_force() -> None:
    from yori.hardware.sim import MujocoBackend, SimOptions
    from yori.robot.description import load_description

    cell = Cell.from_recipe(RECIPE)
    backend = MujocoBackend(SimOptions(scene=cell.scene()))
    wrist = load_description().joint_index("left_wrist_pitch")
    normal: list[float] = []
    pan_wrist: list[float] = []
    last = [-1.0]

    def observe(rt: object) -> None:
        modes = rt.modes  # type: ignore[attr-defined]
        if modes.get("right") is None or modes["right"].kind != "compliant":
            return
        pan_wrist.append(abs(float(rt.state.tau[wrist])))  # type: ignore[attr-defined]
        if rt.t - last[0] >= 0.1:  # type: ignore[attr-defined]
            last[0] = rt.t  # type: ignore[attr-defined]
            normal.append(_contact_normal(backend, "squeegee"))

    result = cell.execute(backend, predicted=cell.predict(), observers=(observe,))
    assert result.status == "completed", result.reason
    pressing = [f for f in normal if f > 0.0]
    assert len(pressing) >= 20  # 3 strokes and returns, in contact
    # press_force: 2 N fed forward plus the spring's preload (press_force): ~4 N nominal
    assert 1.0 < float(np.median(pressing)) < 6.0
    assert max(pan_wrist) < 8.5  # limit 10.5 N m (it reached 10.3-10.6 before)


def test_press_torques_do_the_virtual_work_of_the_press() -> None:
    """tau . dq == f . dp for a small motion of either arm (the press's force at the squeegee's
    tool point, the holding arm's share at that point carried by its tool-point link)."""
    from yori.engine.validation.press_torques import press_torques
    from yori.robot.model import RobotModel
    from yori.skills.base import ControlMode

    model = RobotModel.load()
    desc = model.description
    rng = np.random.default_rng(7)
    q = rng.uniform(-0.6, 0.6, model.nq)
    names = tuple(desc.joint_names)
    mode = ControlMode.compliant(300.0, 5.0, against="left")
    tau = press_torques(model, q[None, :], names, {"right": mode})
    assert tau is not None
    p = model.fk(q, "right_tcp")[:3, 3]
    tcp_p = np.linalg.solve(model.fk(q, "left_tcp"), np.append(p, 1.0))  # in the left tcp frame
    for arm, force in (("right", -5.0), ("left", 5.0)):
        joints = list(desc.chain_indices(arm))[1:]
        dq = np.zeros(model.nq)
        dq[joints] = rng.normal(0.0, 1e-6, len(joints))
        if arm == "right":
            dp = model.fk(q + dq, "right_tcp")[:3, 3] - p
        else:
            dp = (model.fk(q + dq, "left_tcp") @ tcp_p)[:3] - p
        work = force * dp[2]
        assert float(tau[0] @ dq) == pytest.approx(work, rel=1e-4, abs=1e-12)
    assert tau[0, desc.joint_index("waist")] == 0.0  # the two shares cancel at the waist


def test_validate_refuses_a_press_the_pan_arm_cannot_hold(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from yori.cli import main

    text = RECIPE.read_text(encoding="utf-8").replace("press_force: 2 N", "press_force: 25 N")
    recipe = tmp_path / "hard_press.yaml"
    recipe.write_text(text, encoding="utf-8")
    assert main(["validate", str(recipe), "--level", "dynamic"]) == 3
    out = capsys.readouterr().out
    line = next(i for i, t in enumerate(text.splitlines(), 1) if "- sweep:" in t)
    hits = [t for t in out.splitlines() if f"hard_press.yaml:{line}:" in t and "D001" in t]
    wrist = [t for t in hits if "torque of left_wrist_pitch" in t]  # the pan arm's wrist
    assert wrist and all("step 'sweep'" in t for t in hits)
    peak = max(abs(float(t.split("reaches ")[1].split(" at")[0])) for t in wrist)
    # 4.2 N m holding the pan, plus the contact (25 N fed forward, 25 N of preload) ~0.44 m out
    assert 20.0 < peak < 32.0
