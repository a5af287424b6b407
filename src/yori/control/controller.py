"""The one small interface every joint-torque controller implements."""

from __future__ import annotations

import abc
from typing import ClassVar

from yori.control.reference import Reference
from yori.hardware.backend import JointCommand, JointState

__all__ = ["Controller"]


class Controller(abc.ABC):
    """Turns (measured state, reference) into a :class:`JointCommand`, once per 1 ms tick.

    Construction is cheap (no solver setup, no I/O); controllers with memory (MPC warm
    start, filters) clear it in :meth:`reset`, which the control loop calls before a run.
    ``compute`` must not block and must not raise for a reachable state: what goes wrong at
    run time is the safety guard's business.
    """

    #: Short name for logs and tables ("pd", "inverse_dynamics", ...).
    name: ClassVar[str] = "controller"

    def reset(self) -> None:
        """Forget state kept between ticks. Default: nothing to forget."""
        return None

    @abc.abstractmethod
    def compute(self, state: JointState, reference: Reference) -> JointCommand:
        """The command for this tick."""
