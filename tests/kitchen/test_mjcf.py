"""The generated MJCF: in sync, compiles, steps without warnings, settles, clear of the robot."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from yori.kitchen import KitchenLayout, parse_layout, site_name
from yori.kitchen.mjcf import SETTLE_CLEARANCE, cell_xml, inspect_robot, joint_name, scene_xml
from yori.kitchen.paths import cell_path, generate, model_dir, robot_xml_path, scene_path

from .conftest import DATA

SETTLE_SECONDS = 1.0


def _robot_geoms(m, root: str) -> list[int]:  # type: ignore[no-untyped-def]
    root_id = m.body(root).id
    out = []
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        while b not in (0, root_id):
            b = int(m.body_parentid[b])
        if b == root_id:
            out.append(g)
    return out


def _step_holding_robot(mujoco, m, d, seconds: float) -> None:  # type: ignore[no-untyped-def]
    """Step with the robot held by gravity compensation (stands in for a controller)."""
    dofs = [int(m.jnt_dofadr[j]) for j in range(m.njnt) if m.jnt_type[j] != 0]
    for _ in range(round(seconds / m.opt.timestep)):
        d.qfrc_applied[:] = 0.0
        d.qfrc_applied[dofs] = d.qfrc_bias[dofs]
        mujoco.mj_step(m, d)


@pytest.fixture(scope="module")
def scene(mujoco):  # type: ignore[no-untyped-def]
    m = mujoco.MjModel.from_xml_path(str(scene_path()))
    return m


def test_shipped_files_are_in_sync_with_the_generator(layout: KitchenLayout) -> None:
    rel = Path(os.path.relpath(robot_xml_path(), model_dir())).as_posix()
    hint = "regenerate with `yori-cli kitchen generate`"
    assert cell_path().read_text() == cell_xml(layout), hint
    assert scene_path().read_text() == scene_xml(layout, rel, inspect_robot(robot_xml_path())), hint


def test_model_folder_is_menagerie_style() -> None:
    for name in ("scene.xml", "cell.xml", "README.md", "LICENSE", "CHANGELOG.md"):
        assert (model_dir() / name).is_file(), name
    assert "Apache License" in (model_dir() / "LICENSE").read_text()


@pytest.mark.parametrize("which", ["scene", "cell"])
def test_scene_compiles_and_steps_without_warnings(mujoco, which: str) -> None:  # type: ignore[no-untyped-def]
    path = scene_path() if which == "scene" else cell_path()
    m = mujoco.MjModel.from_xml_path(str(path))
    assert m.opt.timestep == pytest.approx(0.001) or which == "cell"
    d = mujoco.MjData(m)
    _step_holding_robot(mujoco, m, d, SETTLE_SECONDS)
    warnings = {mujoco.mjtWarning(i).name: int(w.number) for i, w in enumerate(d.warning)}
    assert not any(warnings.values()), warnings
    assert np.all(np.isfinite(d.qpos))


def test_every_frame_has_a_site_at_its_pose(mujoco, scene, layout: KitchenLayout) -> None:  # type: ignore[no-untyped-def]
    d = mujoco.MjData(scene)
    mujoco.mj_forward(scene, d)
    for frame in layout.frames().values():
        site = scene.site(site_name(frame.name))
        p = d.site_xpos[site.id]
        offset = np.array([0, 0, SETTLE_CLEARANCE]) if frame.movable else np.zeros(3)
        assert p == pytest.approx(np.array(frame.position) + offset, abs=1e-6), frame.name
        R = d.site_xmat[site.id].reshape(3, 3)
        assert pytest.approx(frame.rotation, abs=1e-6) == R, frame.name
    for arm in ("left", "right"):
        assert scene.site(f"{arm}_tcp").id >= 0


def test_movables_settle_where_the_layout_puts_them(mujoco, scene, layout: KitchenLayout) -> None:  # type: ignore[no-untyped-def]
    d = mujoco.MjData(scene)
    _step_holding_robot(mujoco, scene, d, SETTLE_SECONDS)
    for body in (*layout.tool_specs, *layout.object_specs):
        j = scene.joint(joint_name(body.name))
        v = d.qvel[j.dofadr[0] : j.dofadr[0] + 6]
        assert np.abs(v[:3]).max() < 1e-3, (body.name, v)  # m/s
        assert np.abs(v[3:]).max() < 1e-2, (body.name, v)  # rad/s
        start = layout.body_pose(body.name)[:3, 3]
        end = d.qpos[j.qposadr[0] : j.qposadr[0] + 3]
        assert np.linalg.norm(end - start) < 0.005, (body.name, end - start)
        assert scene.body(body.name).mass[0] == pytest.approx(body.mass)


def test_movables_fall_and_rest_when_released(mujoco, scene, layout: KitchenLayout) -> None:  # type: ignore[no-untyped-def]
    """Lift the steak 0.2 m above the cooktop's pan and let go: it lands on the pan and stops."""
    d = mujoco.MjData(scene)
    mujoco.mj_forward(scene, d)
    j = scene.joint(joint_name("steak"))
    a = j.qposadr[0]
    pan = np.array(layout.frame("cooktop.pan_mount").position)
    d.qpos[a : a + 3] = pan + np.array([0.0, 0.0, 0.05 + 0.2])
    _step_holding_robot(mujoco, scene, d, SETTLE_SECONDS)
    z = d.qpos[a + 2]
    pan_top = pan[2] + layout.tools()["induction_pan"].size[2]
    assert z == pytest.approx(pan_top, abs=0.005)
    assert np.abs(d.qvel[j.dofadr[0] : j.dofadr[0] + 3]).max() < 1e-3


def test_cell_is_clear_of_the_robot_at_home(mujoco, scene) -> None:  # type: ignore[no-untyped-def]
    d = mujoco.MjData(scene)
    mujoco.mj_forward(scene, d)
    robot = _robot_geoms(scene, inspect_robot(robot_xml_path()).root)
    cell = [g for g in range(scene.ngeom) if g not in set(robot) and scene.geom(g).name != "floor"]
    assert len(robot) > 10 and len(cell) > 50
    fromto = np.zeros(6)
    closest = min(mujoco.mj_geomDistance(scene, d, a, b, 1.0, fromto) for a in robot for b in cell)
    assert closest > 0.03  # m of clearance between any robot geom and the cell at home
    for i in range(d.ncon):  # and no contact at all involving the robot
        c = d.contact[i]
        assert c.geom1 not in robot and c.geom2 not in robot


def test_robot_not_at_layout_pose_is_attached_in_a_frame(mujoco, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    robot = DATA / "placeholder_robot.xml"
    text = (model_dir().parent.parent / "data" / "kitchens" / "yori_cell.yaml").read_text()
    layout = parse_layout(text.replace("yaw: 0.0\nring", "yaw: 0.5\nring"))
    _, scene = generate(layout, tmp_path, robot)
    assert "<attach" in scene.read_text()
    m = mujoco.MjModel.from_xml_path(str(scene))
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    assert d.xpos[m.body("base").id] == pytest.approx([0.0, 0.0, 1.25])
    R = d.xmat[m.body("base").id].reshape(3, 3)
    assert np.arctan2(R[1, 0], R[0, 0]) == pytest.approx(0.5)
    # modules turn with the robot: the cooktop (ring 0) is straight ahead of the rotated robot
    assert d.site_xpos[m.site("cooktop__pan_mount").id][:2] == pytest.approx(
        0.88 * np.array([np.cos(0.5), np.sin(0.5)])
    )
