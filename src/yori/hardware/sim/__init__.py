"""The MuJoCo simulation backend (needs the ``sim`` extra: mujoco)."""

from yori.hardware.sim.mujoco_backend import MujocoBackend, SimError
from yori.hardware.sim.options import SimOptions, default_scene

__all__ = ["MujocoBackend", "SimError", "SimOptions", "default_scene"]
