"""Several orders at once: recipes as task graphs, a CP-SAT scheduler, online rescheduling.

* :mod:`~yori.scheduling.graph` -- tasks, precedence edges and resource holds (plain values),
* :mod:`~yori.scheduling.from_recipe` -- the task graph of a compiled recipe, with durations from
  the predicted plans and the appliance models,
* :mod:`~yori.scheduling.solver` -- the CP-SAT model (extra ``schedule``: ``ortools``),
* :mod:`~yori.scheduling.reschedule` -- freeze what has started, re-solve the rest,
* :mod:`~yori.scheduling.service` -- orders placed over time, one schedule kept up to date,
* :mod:`~yori.scheduling.execution` -- each order of a schedule run in the MuJoCo kitchen,
* :mod:`~yori.scheduling.report` -- the schedule as a table.

See docs/scheduling.md.
"""

from yori.scheduling.graph import Edge, Hold, Task, TaskGraph
from yori.scheduling.reschedule import Rescheduled, reschedule
from yori.scheduling.solver import Schedule, Slot, SolveOptions, solve

__all__ = [
    "Edge",
    "Hold",
    "Rescheduled",
    "Schedule",
    "Slot",
    "SolveOptions",
    "Task",
    "TaskGraph",
    "reschedule",
    "solve",
]
