"""Compile a scene for the MuJoCo backend: payload masses, hold welds, actuator options.

The scene file stays as written; everything the backend adds is done on an ``MjSpec`` before
compiling:

* a point mass per configured payload, as a child body ``{arm}_payload`` of the arm's last link
  at the ``{arm}_tcp`` site (what :meth:`yori.robot.model.RobotModel.with_payload` models);
* one inactive weld equality ``yori_hold_{arm}_{object}`` per arm and free-body object, switched
  on by :meth:`MujocoBackend.attach`, and a contact exclusion between the object and the arm's
  last link so a held object does not fight the tool flange;
* joint friction (``frictionloss``) and rotor inertia (``armature``) from the description.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from yori._optional import require
from yori.exceptions import InvalidInputError, UnknownNameError
from yori.hardware.sim.options import SimOptions, default_scene
from yori.robot.description import ARMS, RobotDescription

__all__ = ["CompiledScene", "compile_scene", "poses"]

#: Rotational inertia given to a payload point mass (MuJoCo needs a positive one), kg m^2.
_POINT_INERTIA = 1e-7
#: MuJoCo's dry friction is a soft constraint; these make it hold (creep ~1e-3 of free motion).
_FRICTION_SOLREF = (0.005, 1.0)
_FRICTION_SOLIMP = (0.99, 0.999, 0.001, 0.5, 2.0)


@dataclass(frozen=True)
class CompiledScene:
    """The compiled model and the indices the backend needs."""

    model: Any
    """``mujoco.MjModel``."""
    qpos_adr: tuple[int, ...]
    dof_adr: tuple[int, ...]
    actuator_ids: tuple[int, ...]
    ctrl_low: np.ndarray
    ctrl_high: np.ndarray
    free_bodies: tuple[str, ...]
    hold_eq: dict[tuple[str, str], int]
    """(arm, object) -> equality id of the weld that holds it."""
    flange_body: dict[str, int]
    """arm -> body id of the arm's last link (the one carrying the tcp site)."""
    substeps: int
    qpos_idx: np.ndarray = field(init=False)
    dof_idx: np.ndarray = field(init=False)
    actuator_idx: np.ndarray = field(init=False)
    """The addresses above as index arrays (a tuple is converted on every use, every tick)."""
    _ids: dict[tuple[int, str], int] = field(init=False, default_factory=dict)
    _id_arrays: dict[tuple[int, tuple[str, ...]], np.ndarray] = field(
        init=False, default_factory=dict
    )

    def __post_init__(self) -> None:
        for name in ("qpos", "dof", "actuator"):
            adr = self.actuator_ids if name == "actuator" else getattr(self, f"{name}_adr")
            object.__setattr__(self, f"{name}_idx", np.array(adr, dtype=np.intp))

    def id(self, kind: Any, name: str) -> int:
        """``mj_name2id`` of ``name`` (a ``mjtObj`` kind), remembered: -1 when there is none."""
        key = (int(kind), name)
        i = self._ids.get(key)
        if i is None:
            i = int(require("mujoco").mj_name2id(self.model, kind, name))
            if i >= 0:
                self._ids[key] = i
        return i

    def ids(self, kind: Any, names: tuple[str, ...]) -> np.ndarray | None:
        """:meth:`id` of each of ``names`` as an index array (remembered per tuple); None when
        the scene lacks one of them."""
        key = (int(kind), names)
        out = self._id_arrays.get(key)
        if out is None:
            out = np.array([self.id(kind, n) for n in names], dtype=np.intp)
            if (out < 0).any():
                return None
            self._id_arrays[key] = out
        return out


def poses(xmat: np.ndarray, xpos: np.ndarray) -> np.ndarray:
    """4 x 4 homogeneous poses from MuJoCo's (k, 9) rotations and (k, 3) positions."""
    k = len(xpos)
    pose = np.zeros((k, 4, 4))
    pose[:, :3, :3] = np.reshape(xmat, (k, 3, 3))
    pose[:, :3, 3] = xpos
    pose[:, 3, 3] = 1.0
    return pose


def _last_link(spec: Any, arm: str) -> Any:
    site = spec.site(f"{arm}_tcp")
    if site is None:
        raise InvalidInputError(f"scene has no site '{arm}_tcp': does it include robot.xml?")
    return site, site.parent


def compile_scene(options: SimOptions, description: RobotDescription) -> CompiledScene:
    """Build the ``MjModel`` for ``options`` (see the module docstring): the scene's
    ``MjSpec`` gains the payloads and the hold welds, is compiled, and the compiled model gets
    the joints' friction and rotor inertia and the control period's substeps."""
    mujoco = require("mujoco")
    path = options.scene or default_scene()
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except (ValueError, OSError) as exc:  # mujoco raises ValueError on parse errors
        raise InvalidInputError(f"{path}: cannot load MuJoCo scene: {exc}") from exc
    _add_payloads(spec, options)
    free = [
        b.name
        for b in spec.bodies
        if any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in b.joints) and b.name
    ]
    flange_names = {arm: _last_link(spec, arm)[1].name for arm in ARMS}
    _add_holds(mujoco, spec, options, flange_names, free)
    try:
        model = spec.compile()
    except ValueError as exc:
        raise InvalidInputError(f"{path}: cannot compile MuJoCo scene: {exc}") from exc

    def ident(kind: Any, name: str) -> int:
        i = int(mujoco.mj_name2id(model, kind, name))
        if i < 0:
            raise InvalidInputError(f"{path}: scene lacks {name!r} (does it include robot.xml?)")
        return i

    joints = [ident(mujoco.mjtObj.mjOBJ_JOINT, n) for n in description.joint_names]
    acts = [ident(mujoco.mjtObj.mjOBJ_ACTUATOR, n) for n in description.joint_names]
    dof_adr = tuple(int(model.jnt_dofadr[j]) for j in joints)
    _set_joint_dynamics(model, options, description, dof_adr)
    substeps = _substeps(mujoco, model, options)
    hold_eq = {
        (arm, obj): ident(mujoco.mjtObj.mjOBJ_EQUALITY, f"yori_hold_{arm}_{obj}")
        for arm in ARMS
        for obj in free
    }
    limits = model.actuator_ctrlrange[acts]
    return CompiledScene(
        model=model,
        qpos_adr=tuple(int(model.jnt_qposadr[j]) for j in joints),
        dof_adr=dof_adr,
        actuator_ids=tuple(acts),
        ctrl_low=np.array(limits[:, 0], dtype=float),
        ctrl_high=np.array(limits[:, 1], dtype=float),
        free_bodies=tuple(free),
        hold_eq=hold_eq,
        flange_body={arm: ident(mujoco.mjtObj.mjOBJ_BODY, flange_names[arm]) for arm in ARMS},
        substeps=substeps,
    )


def _add_payloads(spec: Any, options: SimOptions) -> None:
    """A point mass ``{arm}_payload`` at each arm's tool point for each configured payload."""
    for arm, mass in options.payloads.items():
        if arm not in ARMS:
            raise UnknownNameError("arm", arm, ARMS)
        if mass <= 0.0:
            continue
        site, link = _last_link(spec, arm)
        body = link.add_body(name=f"{arm}_payload", pos=list(site.pos))
        body.mass = float(mass)
        body.ipos = [0.0, 0.0, 0.0]
        body.iquat = [1.0, 0.0, 0.0, 0.0]
        body.inertia = [_POINT_INERTIA] * 3
        body.explicitinertial = True


def _add_holds(
    mujoco: Any, spec: Any, options: SimOptions, flange_names: dict[str, str], free: list[str]
) -> None:
    """One inactive weld per arm and free body (``attach`` switches it on), and no contact
    between the body and the arm's last link."""
    for arm in ARMS:
        for obj in free:
            spec.add_equality(
                name=f"yori_hold_{arm}_{obj}",
                type=mujoco.mjtEq.mjEQ_WELD,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1=flange_names[arm],
                name2=obj,
                active=0,
                solref=list(options.weld_solref),
            )
            spec.add_exclude(bodyname1=flange_names[arm], bodyname2=obj)


def _set_joint_dynamics(
    model: Any, options: SimOptions, description: RobotDescription, dof_adr: tuple[int, ...]
) -> None:
    """Each joint's dry friction and rotor inertia from the description (zero when off)."""
    for spec_j, dof in zip(description.joints, dof_adr, strict=True):
        model.dof_frictionloss[dof] = spec_j.actuator.friction if options.friction else 0.0
        model.dof_armature[dof] = spec_j.actuator.armature if options.rotor_inertia else 0.0
        if options.friction:
            model.dof_solref[dof] = _FRICTION_SOLREF
            model.dof_solimp[dof] = _FRICTION_SOLIMP


def _substeps(mujoco: Any, model: Any, options: SimOptions) -> int:
    """Physics steps per control period (sleeping enabled when asked); the period must be a
    whole number of the scene's timesteps."""
    if options.sleep:
        model.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    timestep = float(model.opt.timestep)
    substeps = round(options.dt / timestep)
    if substeps < 1 or abs(substeps * timestep - options.dt) > 1e-9:
        raise InvalidInputError(
            f"control period {options.dt} s is not a multiple of the scene timestep {timestep} s"
        )
    return int(substeps)
