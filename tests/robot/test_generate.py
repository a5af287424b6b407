"""The shipped URDF/MJCF are exactly what the description generates; the model folder is complete."""

from __future__ import annotations

import mujoco
import pinocchio as pin

from yori.robot.description import load_description
from yori.robot.generate import generated_files, main
from yori.robot.paths import model_dir


def test_shipped_models_are_in_sync_with_the_description() -> None:
    for path, text in generated_files().items():
        assert path.read_text(encoding="utf-8") == text, (
            f"{path.name} is stale: run `python -m yori.robot.generate`"
        )
    assert main(["--check"]) == 0


def test_model_folder_follows_menagerie_layout() -> None:
    folder = model_dir()
    for name in (
        "description.yaml",
        "robot.xml",
        "robot.urdf",
        "scene.xml",
        "README.md",
        "LICENSE",
        "CHANGELOG.md",
    ):
        assert (folder / name).is_file(), f"missing {name}"


def test_urdf_and_mjcf_agree_on_joints_limits_and_masses() -> None:
    desc = load_description()
    folder = model_dir()
    mj = mujoco.MjModel.from_xml_path(str(folder / "robot.xml"))
    pm = pin.buildModelFromUrdf(str(folder / "robot.urdf"))
    assert tuple(pm.names[1:]) == desc.joint_names
    assert tuple(mj.joint(i).name for i in range(mj.njnt)) == desc.joint_names
    for i, j in enumerate(desc.joints):
        assert mj.jnt_range[i].tolist() == [j.lower, j.upper]
        assert pm.lowerPositionLimit[i] == j.lower and pm.upperPositionLimit[i] == j.upper
        assert mj.actuator_ctrlrange[i].tolist() == [-j.effort_limit, j.effort_limit]
    assert abs(sum(mj.body_mass) - sum(i.mass for i in pm.inertias)) < 1e-9


def test_arm_mass_is_plausible() -> None:
    """Seed 2.1.3: one arm of the prototype weighs 4.39 kg; the BEAR arm is of that order."""
    mj = mujoco.MjModel.from_xml_path(str(model_dir() / "robot.xml"))
    arm = sum(mj.body(f"left_link{i}").mass[0] for i in range(2, 7)) + 0.925  # + yaw actuator
    assert 3.5 < arm < 5.5
