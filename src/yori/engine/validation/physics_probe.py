"""The probe behind the ``physics`` check: what a simulated run looked like, step by step.

* :class:`Recorder` is the executor's log sink (the ``log`` argument of :meth:`Cell.execute`):
  it keeps every step's start and end with the simulation state at that instant (joint
  positions, every body's position) and, if the executor logs them, the appliance statuses;
* :func:`probe_backend` is the kitchen's :class:`MujocoBackend` that, after every control tick,
  records each contact between a robot geom (contype 2) and a static cell geom or a movable
  that no arm holds; its ``close`` is deferred to ``shutdown`` so the check can look at the
  final state;
* :func:`settle` lets released objects come to rest after a run; :func:`replay_appliances`
  re-runs the run's appliance commands at their simulated times on a fresh simulated kitchen
  (used while the executor does not log appliance statuses; appliances do not depend on the
  arms, so the statuses are the run's).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["ProbeStep", "Recorder", "probe_backend", "replay_appliances", "settle"]

_ROBOT, _STATIC, _MOVABLE = (2, 1), (1, 2), (3, 3)  # (contype, conaffinity), kitchen.mjcf


@dataclass
class ProbeStep:
    step_id: str
    name: str
    where: str
    started: float
    finished: float | None = None
    kind: str = ""
    reason: str = ""
    q_end: np.ndarray | None = None
    xpos_end: np.ndarray | None = None
    xmat_end: np.ndarray | None = None
    xipos_end: np.ndarray | None = None
    q_ref_end: np.ndarray | None = None
    """The reference the step ended on (its plan's last configuration: the one the checks
    validated, or the one it planned afresh at run time)."""


class Recorder:
    """The executor's log sink: step life cycle, with the simulation state at each step end."""

    records_motion = False
    """Joint states, commands and poses are not kept (their methods return False)."""

    def __init__(self) -> None:
        self.backend: Any = None
        self.steps: dict[str, ProbeStep] = {}
        self.order: list[str] = []
        self.active: list[str] = []
        self.fault_at: tuple[float, str] | None = None
        self.appliances: dict[str, dict[str, Any]] = {}
        self.contacts: list[tuple[float, str, str]] = []
        """(t, arm or '' for the torso, 'robot geom / other geom') per touching tick."""
        self.runtime: Any = None
        self.on_step: Any = None
        """``on_step(step name, t)`` at each step start (the validation's progress), or None."""

    def observe(self, rt: Any) -> None:
        """Executor observer: keeps the running cell, to read the reference at step ends."""
        self.runtime = rt

    def event(self, kind: Any, t: float | None = None, **f: Any) -> None:
        kind, t, sid = str(getattr(kind, "value", kind)), float(t or 0.0), f.get("step_id")
        if kind == "step_started" and sid is not None:
            self.steps[sid] = ProbeStep(sid, f.get("step_name") or "", f.get("source") or "", t)
            if self.on_step is not None:
                self.on_step(f"{sid} {f.get('step_name') or ''}".strip(), t)
            self.order.append(sid)
            self.active.append(sid)
        elif kind in ("step_succeeded", "step_failed", "step_cancelled") and sid in self.steps:
            s = self.steps[sid]
            s.finished, s.kind, s.reason = t, kind, str(f.get("message", ""))
            s.q_end = self.backend.true_state()[0].copy()
            s.xpos_end = np.array(self.backend.data.xpos, copy=True)
            s.xmat_end = np.array(self.backend.data.xmat, copy=True).reshape(-1, 3, 3)
            s.xipos_end = np.array(self.backend.data.xipos, copy=True)
            if self.runtime is not None:
                s.q_ref_end = np.array(self.runtime.q_ref, copy=True)
            if sid in self.active:
                self.active.remove(sid)
        elif kind == "fault":
            self.fault_at = self.fault_at or (t, str(f.get("message", "")))

    def fault(self, t: float, fault: Any, *, as_event: bool = True) -> None:
        """RunLog's fault(): the first fault is the one that stopped the run."""
        self.event("fault", t, message=fault.reason)

    def appliance(self, t: float, appliance: str, type_name: str, status: Any) -> bool:
        self.appliances[appliance] = dict(status)
        return True

    def joint_state(self, state: Any) -> bool:
        return False

    def joint_command(self, t: float, command: Any, applied: Any = None) -> bool:
        return False

    def tool_pose(self, arm: str, t: float, T: Any, frame_id: str = "body") -> bool:
        return False

    def object_pose(self, name: str, t: float, T: Any, frame_id: str = "world") -> bool:
        return False

    def contact(self, t: float, arm: str, pair: str) -> None:
        self.contacts.append((t, arm, pair))


def probe_backend(scene: Path, recorder: Recorder) -> Any:
    from yori.hardware.sim import MujocoBackend, SimOptions
    from yori.robot.description import ARMS

    class Probe(MujocoBackend):
        """Counts robot contacts each tick; ``close`` waits until the check has looked."""

        _kinds: _GeomKinds | None = None

        def close(self) -> None:
            pass

        def shutdown(self) -> None:
            super().close()

        def write_command(self, command: Any) -> None:
            super().write_command(command)
            data = self.data
            n = int(data.ncon)
            if n == 0:
                return
            kinds = self._kinds
            if kinds is None or kinds.model is not self.model:
                kinds = self._kinds = _GeomKinds(self.model)
            hits = kinds.touching(data, n)
            if not hits:
                return
            model = kinds.model
            held = {self.body_id(h) for h in (self.held(a) for a in ARMS) if h is not None}
            for r, o, movable in hits:
                if movable and int(model.geom_bodyid[o]) in held:
                    continue
                body = model.body(int(model.geom_bodyid[r])).name
                arm = next((a for a in ARMS if body.startswith(f"{a}_")), "")
                recorder.contact(data.time, arm, f"{_geom(model, r)} / {_geom(model, o)}")

    backend = Probe(SimOptions(scene=scene))
    recorder.backend = backend
    return backend


class _GeomKinds:
    """Which geoms are the robot's, the static cell's and movables (by contype/conaffinity,
    kitchen.mjcf), worked out once per model: the probe looks at every contact every tick."""

    OTHER, ROBOT, STATIC, MOVABLE = range(4)

    def __init__(self, model: Any) -> None:
        self.model = model
        kind = np.stack([model.geom_contype, model.geom_conaffinity], axis=1)
        self.code = np.full(int(model.ngeom), self.OTHER, dtype=np.intp)
        for code, pair in ((self.ROBOT, _ROBOT), (self.STATIC, _STATIC), (self.MOVABLE, _MOVABLE)):
            self.code[np.all(kind == pair, axis=1)] = code
        self.pairs = np.zeros((4, 4), dtype=bool)
        """Pairs of codes the probe looks at: a robot geom and a static geom or a movable."""
        for other in (self.STATIC, self.MOVABLE):
            self.pairs[self.ROBOT, other] = self.pairs[other, self.ROBOT] = True

    def touching(self, data: Any, n: int) -> list[tuple[int, int, bool]]:
        """(robot geom, other geom, whether the other is a movable) of each of the first
        ``n`` contacts that touches (distance <= 0) between a robot geom and a static geom
        or a movable, in contact order (one lookup per contact for the usual none)."""
        geoms = np.asarray(data.contact.geom[:n])
        code = self.code[geoms]
        look = self.pairs[code[:, 0], code[:, 1]]
        if not look.any():
            return []
        look &= np.asarray(data.contact.dist[:n]) <= 0.0
        out = []
        for i in np.flatnonzero(look):
            g1, g2 = int(geoms[i, 0]), int(geoms[i, 1])
            r, o = (g1, g2) if self.code[g1] == self.ROBOT else (g2, g1)
            out.append((r, o, bool(self.code[o] == self.MOVABLE)))
        return out


def _geom(model: Any, g: int) -> str:
    name = model.geom(int(g)).name
    return name or f"{model.body(int(model.geom_bodyid[g])).name}#geom{int(g)}"


def settle(backend: Any, robot: Any, seconds: float) -> None:
    """Gravity compensation plus damping for ``seconds`` (released objects come to rest)."""
    from yori.hardware.backend import JointCommand

    for _ in range(round(seconds / backend.dt)):
        state = backend.read_state()
        cmd = JointCommand.damping(backend.n, 5.0)
        backend.write_command(JointCommand(robot.gravity(state.q), dq=cmd.dq, kd=cmd.kd))


def replay_appliances(
    cell: Any, leaves: list[tuple[ProbeStep, Any]], end: float
) -> dict[str, dict[str, Any]]:
    """Appliance statuses at ``end``, the run's commands sent at their simulated times."""
    from yori.world.appliances import CellAppliances

    shadow = CellAppliances(cell.layout)
    commands = sorted(
        (s.started, i, sent)
        for i, (s, p) in enumerate(leaves)
        if (sent := p.call.params.appliance_command()) is not None
    )
    t = 0.0
    for when, _i, params in [*commands, (end, -1, None)]:
        while t < when:
            shadow.advance_to(t)
            t += 0.02
        shadow.advance_to(when)
        if params is not None:
            shadow.command(*params)
    return {
        name: {**st.values, "_error": int(st.error)} for name, st in shadow.manager.statuses.items()
    }
