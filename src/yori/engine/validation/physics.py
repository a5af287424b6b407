"""The ``physics`` level of the validation ladder: the whole dish in MuJoCo, no realtime pacing.

The recipe runs through :meth:`Cell.execute` on the kitchen scene with a probe: the executor's
log sink records every step's start and end (and the simulation state at that moment), and the
backend counts contacts every control tick. Findings, each at the step's ``file:line:col``:

* ``P001`` a step failed in the simulation (its reason); ``P002`` the run faulted (safety guard,
  appliance bus) while the step ran -- later checks are skipped when the run did not complete;
* ``P003`` an object did not end where the recipe says: for ``release`` (``at`` frame, where
  it was let go, or -- food let go above a container -- in the container the belief finally
  has it in; food a later step takes out again: still in that container when a later step
  next uses the container or the food)
  and ``transport`` (the planned pose at ``to``), the simulated body position vs the target, more than
  :data:`OBJECT_TOLERANCE` apart -- a released object is judged after the run (plus
  :data:`SETTLE_S` of settling) unless a later step touches it, a transported one at its step end;
* ``P004`` unplanned contact: a robot geom (contype 2) touching a static cell geom, or a movable
  nobody holds, outside a compliant segment (the segment is looked up in the planned schedule);
* ``P005`` tracking: the run's largest |q_ref - q| over :data:`TRACKING_BOUND`, or a step whose
  arm ends more than :data:`SETTLE_BOUND` from its planned final configuration;
* ``P006`` an appliance does not report the state its last command asks for (``heat``: setpoint
  and heater on; ``off``; basket, door), or reports a module error;
* ``P007`` a grasped object slipped out of its friction grip (:mod:`yori.hardware.sim.grip`):
  the load in the finger faces exceeded ``2 mu_true F`` for longer than the debounce -- at the
  step driving that arm then, naming the object, both coefficients and the force.

Every finding exits 3 (the dish as planned does not work); ``P000`` (the simulation could not
run at all: an exception in the executor or the scene) exits 1. ``P100`` notes give each step's
planned and simulated duration, ``P101`` the dish's (critical path; ``wait until`` counts its
timeout).
"""

from __future__ import annotations

from collections import defaultdict, deque
from collections.abc import Iterable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from yori.engine.validation.checks import CheckContext, register_level
from yori.engine.validation.physics_findings import (
    OBJECT_TOLERANCE,
    Final,
    ObjectCheck,
    Region,
    appliance_problem,
    check_objects,
    compliant_at,
    diag,
    slip_message,
    who,
)
from yori.engine.validation.physics_probe import (
    ProbeStep,
    Recorder,
    probe_backend,
    replay_appliances,
    settle,
)
from yori.engine.validation.physics_timing import (
    SETTLE_BOUND,
    TRACKING_BOUND,
    timing_notes,
    tracking_findings,
)
from yori.exceptions import EXIT_RUNTIME
from yori.kitchen.geometry import is_disc
from yori.schemas.diagnostics import Diagnostic

__all__ = [
    "OBJECT_TOLERANCE",
    "SETTLE_BOUND",
    "SETTLE_S",
    "TRACKING_BOUND",
    "ObjectCheck",
    "appliance_problem",
    "check_objects",
    "physics",
]

SETTLE_S = 0.3
"""Simulated seconds after a completed run before the final object poses are read."""


def physics(ctx: CheckContext) -> Iterable[Diagnostic]:
    if ctx.plan.kind != "recipe":
        return ()
    p = Path(ctx.path)
    return _physics(ctx.path, p.stat().st_mtime, ctx.backend)  # ctx.path: as progress names it


@lru_cache(maxsize=8)
def _physics(path: str, mtime: float, over: str = "sim") -> tuple[Diagnostic, ...]:
    from yori.engine.cell import Cell

    cell = Cell.from_recipe(path)
    predicted = cell.predict()
    recorder = Recorder()
    recorder.on_step = _progress(path, sum(s.plan.duration for s in predicted if s.plan))
    backend = probe_backend(cell.scene(), recorder)
    try:
        try:
            result = cell.execute(
                backend if over == "sim" else _over_bear(backend),
                log=recorder,
                realtime=False,
                progress=None,
                predicted=predicted,
                observers=(recorder.observe,),
            )
        except Exception as exc:
            return (
                diag(
                    "P000",
                    cell.plan.root,
                    f"the simulation could not run: {type(exc).__name__}: {exc}",
                    EXIT_RUNTIME,
                ),
            )
        ran = float(backend.data.time)  # the slips after it are the settle's, not the dish's
        if result.status == "completed":
            settle(backend, cell.robot, SETTLE_S)
        final = Final(
            np.array(backend.data.xpos, copy=True),
            np.array(backend.data.xmat, copy=True).reshape(-1, 3, 3),
            np.array(backend.data.xipos, copy=True),
        )
        bodies = {name: backend.body_id(name) for name in backend.objects}
        slips = tuple(slip for slip in backend.slips if slip.t <= ran + 1e-9)
    finally:
        backend.shutdown()
    run = _Run(cell, predicted, recorder, result, final, bodies, slips)
    return tuple(run.diagnostics())


def _progress(path: str, planned: float) -> Any:
    """The recorder's step callback that reports the run's progress (simulated time against
    the ``planned`` duration, a sequential sum: an upper bound); None without a listener."""
    from yori.engine.validation import progress

    if not progress.listening():
        return None

    def on_step(name: str, t: float) -> None:
        done = min(t / planned, 1.0) if planned > 0 else 0.0
        progress.report(progress.Stage(path, "step", "physics", name, done))

    return on_step


def _over_bear(probe: Any) -> Any:
    """The probe's simulation behind the firmware models on the emulated BEAR buses."""
    from yori.hardware.bear.backend import BearBackend

    return BearBackend(emulate=True, plant=probe)


class _Run:
    """One simulated run and the checks over it."""

    def __init__(
        self,
        cell: Any,
        predicted: list[Any],
        rec: Recorder,
        result: Any,
        final: Final,
        bodies: dict[str, int],
        slips: tuple[Any, ...] = (),
    ) -> None:
        self.cell, self.rec, self.result, self.final, self.bodies = cell, rec, result, final, bodies
        self.slips = slips
        self.predicted = predicted
        queues: dict[tuple[str, str], deque[Any]] = defaultdict(deque)
        for p in predicted:
            queues[(str(p.call.pos), p.call.label)].append(p)
        for node in cell.plan.root.skill_calls():  # on_failure steps are not predicted
            queues.setdefault((str(node.pos), node.label), deque([_Unplanned(node)]))
        self.leaves: list[
            tuple[ProbeStep, Any]
        ] = []  # (executed step, PredictedStep) in start order
        last: dict[tuple[str, str], Any] = {}
        for sid in rec.order:
            s = rec.steps[sid]
            key = (s.where, s.name)
            if key not in queues:
                continue  # a sequence or parallel node
            last[key] = queues[key].popleft() if queues[key] else last.get(key)
            if last[key] is not None:
                self.leaves.append((s, last[key]))

    def diagnostics(self) -> list[Diagnostic]:
        out = self._run_status()
        out += self._contacts()
        if self.result.status == "completed":
            out += check_objects(self._objects())
            out += tracking_findings(self.cell, self.result, self.leaves)
            out += self._appliances()
        out += [diag("P007", self._node_at(t.t, t.arm), slip_message(t)) for t in self.slips]
        return out + timing_notes(self.cell, self.predicted, self.result, self.leaves)

    def _node_at(self, t: float, arm: str) -> Any:
        i = self._driver(t, arm)
        return self.leaves[i][1].call if i >= 0 else self.cell.plan.root

    def _run_status(self) -> list[Diagnostic]:
        status, reason = self.result.status, self.result.reason
        if status == "completed":
            return []
        if status == "failed":
            failed = [(s, p) for s, p in self.leaves if s.kind == "step_failed"]
            s, p = failed[0] if failed else (None, None)
            node = p.call if p is not None else self.cell.plan.root
            at = f" at t={s.finished:.2f} s" if s is not None and s.finished is not None else ""
            return [
                diag(
                    "P001",
                    node,
                    f"{who(node)}: failed in simulation{at}: {s.reason if s else reason}",
                )
            ]
        running = [(s, p) for s, p in self.leaves if s.step_id in self.rec.active]
        t = self.rec.fault_at[0] if self.rec.fault_at else self.result.duration
        nodes = [p.call for _s, p in running] or [self.cell.plan.root]
        return [diag("P002", n, f"{who(n)}: run {status} at t={t:.2f} s: {reason}") for n in nodes]

    def _contacts(self) -> list[Diagnostic]:
        """Each touching tick counts against the step driving that arm then (or the last step
        that drove it: an idle arm left resting on the cell), unless that segment is compliant."""
        bad: dict[int, list[tuple[float, str]]] = defaultdict(list)
        for t, arm, pair in self.rec.contacts:
            i = self._driver(t, arm)
            s, p = self.leaves[i] if i >= 0 else (None, None)
            if (
                s is None
                or p is None
                or (s.finished is not None and t > s.finished + 1e-9)
                or not compliant_at(p, t - s.started)
            ):
                bad[i].append((t, pair))
        out = []
        for i, ticks in sorted(bad.items()):
            node = self.leaves[i][1].call if i >= 0 else self.cell.plan.root
            t0, pair = ticks[0]
            out.append(
                diag(
                    "P004",
                    node,
                    f"{who(node)}: unplanned contact in {len({t for t, _ in ticks})} tick(s) from t={t0:.3f} s, first {pair}",
                )
            )
        return out

    def _driver(self, t: float, arm: str) -> int:
        """Index in ``leaves`` of the step driving ``arm`` ('' = the torso) at ``t``, or -1."""
        ran = [
            i
            for i, (s, p) in enumerate(self.leaves)
            if s.started <= t + 1e-9 and (not arm or arm in p.call.arms)
        ]
        active = [i for i in ran if t <= _end(self.leaves[i][0]) + 1e-9]
        return (active or ran or [-1])[-1]

    def _objects(self) -> list[ObjectCheck]:
        out = []
        later: dict[str, int] = {}
        for i, (_s, p) in enumerate(self.leaves):
            for name in p.call.claims.objects:
                later[name] = i
        for i, (s, p) in enumerate(self.leaves):
            placed = p.call.params.placement()
            if placed is None or s.xpos_end is None:
                continue
            name, target, let_go = placed.object, placed.target, placed.let_go
            if name not in self.bodies:
                continue
            body = self.bodies[name]
            done_with = let_go and later.get(name, i) == i
            # food let go into a container: where the belief finally has it, or -- taken out
            # again later (the steak off the pan) -- where it had it after this step
            settled = (
                self._settled(name, None if done_with else getattr(p, "after", None))
                if let_go
                else None
            )
            if settled is not None:  # fell into a container: it ends where the belief has it
                expected, label = settled[0], settled[1]
            elif target is None:  # released in place: it must stay where it was let go
                expected, label = s.xpos_end[body], "where it was released"
            elif target in self.bodies:  # onto a tool or object: on top of it
                spec = self.cell.layout.body(target)
                top = np.array([0.0, 0.0, float(spec.size[2]) if spec is not None else 0.0])
                expected, label = s.xpos_end[self.bodies[target]] + top, f"on {target}"
            elif not let_go and getattr(p, "after", None) is not None:
                # carried to a frame: where the plan has it there (with the waist fixed a 5-DoF
                # arm puts the load's centre on the frame, its orientation as it can; the
                # kinematic level answers for the plan, this level for the motion)
                planned = self.cell.context(p.after).pose(name)[:3, 3]
                expected, label = planned, f"{target} (as planned)"
            else:
                expected, label = self.cell.layout.frame(target).matrix()[:3, 3], target
            if settled is not None and settled[2] in self.bodies:
                # in its container at the end -- or, taken out again later, when a later step
                # next uses the container or the food (after falling in, before leaving)
                at = self.final if done_with else self._next_use(i, (name, settled[2]))
                region = self._inside(name, settled[2], at)
                out.append(ObjectCheck(p.call, name, label, expected, at.xipos[body], region))
                continue
            observed = self.final.xpos[body] if done_with else s.xpos_end[body]
            out.append(ObjectCheck(p.call, name, label, np.asarray(expected), np.asarray(observed)))
        return out

    def _next_use(self, i: int, names: tuple[str, ...]) -> Final:
        """Body poses at the end of the first executed step after leaf ``i`` that claims one
        of ``names`` (of leaf ``i`` itself when none does)."""
        s = next(
            (
                s
                for s, p in self.leaves[i + 1 :]
                if set(names) & (p.call.claims.objects | p.call.claims.tools)
                and s.xipos_end is not None
            ),
            self.leaves[i][0],
        )
        return Final(s.xpos_end, s.xmat_end, s.xipos_end)  # type: ignore[arg-type]

    def _inside(self, food: str, container: str, at: Final) -> Region:
        """Where ``food``'s centre of mass must be at the end to rest in ``container``: over
        its footprint, between its floor and its top plus the food's largest extent."""
        layout = self.cell.layout
        c = layout.body(container)
        f = layout.objects()[food]
        size = c.size if c is not None else (0.0, 0.0, 0.0)
        pose = at.pose(self.bodies[container])
        reach = float(size[2]) + float(max(f.size))
        round_ = c is not None and is_disc(c)
        half = (float(size[0]) / 2, float(size[1]) / 2)
        return Region(pose, half, (-0.02, reach), round_)

    def _settled(self, name: str, after: Any = None) -> tuple[np.ndarray, str, str] | None:
        """Believed position, label and container of food that came to rest in a container
        (body origins, as the simulation's body positions are): in the final belief, or in
        the belief ``after`` a step."""
        if after is None:
            ends = [p.after for p in self.predicted if getattr(p, "after", None) is not None]
            after = ends[-1] if ends else None
        if after is None or name not in after.inside:
            return None
        container = after.inside[name][0]
        return self.cell.context(after).pose(name)[:3, 3], f"in {container}", container

    def _appliances(self) -> list[Diagnostic]:
        last: dict[str, tuple[str, dict[str, Any], Any]] = {}
        for _s, p in self.leaves:
            sent = p.call.params.appliance_command()
            if sent is not None:
                last[sent[0]] = (sent[1], sent[2], p.call)
        statuses = self.rec.appliances or replay_appliances(
            self.cell, self.leaves, self.result.duration
        )
        out = []
        for device, (command, args, call) in last.items():
            status = statuses.get(device)
            if status is None:
                continue
            problem = appliance_problem(command, args, status)
            if problem:
                out.append(diag("P006", call, f"{device} after {command}: {problem}"))
        return out


@dataclass(frozen=True)
class _Unplanned:
    """A step ``predict`` did not plan (an on_failure recovery step)."""

    call: Any
    plan: Any = None


def _end(step: ProbeStep) -> float:
    return float("inf") if step.finished is None else step.finished


register_level("physics", physics, replace=True)
