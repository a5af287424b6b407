"""Options of the MuJoCo backend: what of the real actuators the simulation reproduces."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from yori.robot.paths import model_dir

__all__ = ["SimOptions", "default_scene"]


def default_scene() -> Path:
    """The robot-only scene: floor, light and ``robot.xml`` (1 ms timestep)."""
    return model_dir() / "scene.xml"


@dataclass(frozen=True)
class SimOptions:
    """How :class:`~yori.hardware.sim.MujocoBackend` builds and runs the simulation.

    Everything is off by default: the ideal robot, whose dynamics equal
    :class:`yori.robot.model.RobotModel` (the "perfect model" of the controller tests).
    """

    scene: Path | None = None
    """MJCF scene that includes the robot; None = :func:`default_scene`."""
    dt: float = 0.001
    """Control period; the physics takes ``round(dt / timestep)`` substeps per command."""
    friction: bool = False
    """Coulomb joint friction (``frictionloss``) from each actuator's ``friction``."""
    rotor_inertia: bool = False
    """Reflected rotor inertia (``armature``) from each actuator's ``armature``."""
    encoder_noise: float = 0.0
    """Standard deviation of white noise on the reported joint positions, rad."""
    velocity_noise: float = 0.0
    """Standard deviation of white noise on the reported joint velocities, rad/s."""
    seed: int = 0
    """Seed of the noise generator (re-seeded on every :meth:`connect`)."""
    payloads: Mapping[str, float] = field(default_factory=dict)
    """Point masses (kg) fixed at an arm's tool point: ``{"left": 2.0}``."""
    damping_gain: float | None = None
    """Joint damping gain (N m s/rad) of the latched safe-stop command; None = 5 on joints
    with a peak torque over 20 N m, 0.2 on the light wrists (stable at 1 kHz)."""
    weld_solref: tuple[float, float] = (0.005, 1.0)
    """Constraint stiffness of a held object (time constant s, damping ratio)."""
    sleep: bool = True
    """MuJoCo 4 body sleeping: resting free bodies leave the solver until something touches,
    welds or throws them. The actuated robot never sleeps; trajectories are identical and a
    kitchen with 15 resting objects steps about 10x faster (docs/performance.md)."""
