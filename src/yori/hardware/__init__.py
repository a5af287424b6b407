"""Backends: the MuJoCo simulation, the BEAR actuators, the appliance bus."""

from yori.hardware.backend import Backend, BackendFault, JointCommand, JointState

__all__ = ["Backend", "BackendFault", "JointCommand", "JointState"]
