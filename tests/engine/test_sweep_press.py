"""The squeegee presses the pan with about the force the recipe asks for.

The sweep places the squeegee's tool point so that the held blade's lowest edge is at the pan's
top (``blade_height``), and runs the impedance reference ``press_force / stiffness`` below it.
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
    # press_force: 2 N fed forward plus the reference's sink (press_force / stiffness): ~4 N
    assert 1.0 < float(np.median(pressing)) < 6.0
    assert max(pan_wrist) < 8.5  # limit 10.5 N m (it reached 10.3-10.6 before)
