"""The BEAR bus driver: start-up, the realtime cycle, slow telemetry, faults, safe stop.

One :class:`BearBusDriver` per bus (default topology: waist, left arm, right arm). A tick is
``send(commands)`` then ``collect()`` (or ``cycle`` for both), so a backend can put the
commands of all buses on the wire before it waits for any reply. Any fault stops *this* bus
safely: a damping command to every node, a broadcast E-stop (torque_enable = 3), and after
``FaultLimits.damping_ticks`` ticks torque off; the fault is logged and queued as a
:class:`~yori.hardware.backend.BackendFault`.
"""

from __future__ import annotations

import logging
import time
from collections import deque
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from yori.hardware.backend import BackendFault, FloatArray
from yori.hardware.bear import can_frames as cf
from yori.hardware.bear.bus_types import BusReadout, BusStatus, NodeSpec
from yori.hardware.bear.faults import (
    FaultCode,
    FaultLimits,
    NodeMonitor,
    fault,
)
from yori.hardware.bear.registers import TorqueEnable
from yori.hardware.bear.registers_io import RegisterClient
from yori.hardware.bear.transport import FrameTransport, RxFrame, TransportError

__all__ = ["BearBusDriver", "BusReadout", "BusStatus", "NodeSpec"]

log = logging.getLogger("yori.hardware.bear")

TORQUE_OFF_REPEATS = 5
"""Copies of the final broadcast torque-off a stop sends (NMT frames are not acknowledged)."""
HEARTBEAT_TICKS = 100
"""The realtime cycle adds a broadcast HEARTBEAT every this many ticks (10 Hz at 1 kHz): the
nodes' slow status (error byte, enable state, temperature, voltage) comes back with it."""


class BearBusDriver(RegisterClient):
    """Drives the BEARs of one bus through a :class:`FrameTransport`."""

    def __init__(
        self,
        name: str,
        transport: FrameTransport,
        nodes: Sequence[NodeSpec],
        *,
        limits: FaultLimits | None = None,
        clock: Callable[[], float] = time.perf_counter,
        reply_timeout: float = 0.0008,
        register_timeout: float = 0.05,
        min_firmware: tuple[int, int, int] = (1, 0, 0),
    ) -> None:
        super().__init__(transport, timeout=register_timeout)
        self.name = name
        self.nodes = tuple(nodes)
        self.limits = limits or FaultLimits()
        self.clock = clock
        self.reply_timeout = reply_timeout
        self.min_firmware = min_firmware
        self.status = BusStatus.IDLE
        self.stop_reason: str | None = None
        self.fault_log: list[BackendFault] = []
        self._pending: list[BackendFault] = []
        self._index = {n.bear_id: i for i, n in enumerate(self.nodes)}
        self._monitors = [NodeMonitor(n.joint, n.limits) for n in self.nodes]
        n = len(self.nodes)
        self._q, self._dq, self._tau = np.zeros(n), np.zeros(n), np.zeros(n)
        self._temp, self._volt = np.zeros(n), np.zeros(n)
        self._seq = 0
        self._targets: list[float | None] = [None] * n
        self._miss_window: deque[int] = deque(maxlen=self.limits.miss_window)
        self._error_frames: deque[int] = deque(maxlen=self.limits.miss_window)
        self._last_start: float | None = None
        self._overruns = 0
        self._damping_left = 0
        self._estop_sent = False
        self.ticks = 0
        self.heartbeat_ticks = HEARTBEAT_TICKS
        self._heartbeats = 0
        self.heartbeat_replies: dict[int, cf.HeartbeatReply] = {}
        """The latest slow status of each node (bear id -> its HEARTBEAT_REPLY)."""

    # ---- start-up ----------------------------------------------------------------------------
    def startup(self) -> None:
        """Ping, check firmware, write and verify config, goals := present, enable, verify."""
        from yori.hardware.bear.startup import run_startup

        run_startup(self)
        self.status = BusStatus.RUNNING
        self.stop_reason = None

    # ---- realtime ----------------------------------------------------------------------------
    def cycle(
        self,
        tau_ff: FloatArray,
        q: FloatArray | None = None,
        dq: FloatArray | None = None,
        kp: FloatArray | None = None,
        kd: FloatArray | None = None,
    ) -> BusReadout:
        """One tick: send every node its command, collect the replies, check, react."""
        self.send(tau_ff, q, dq, kp, kd)
        return self.collect()

    def send(
        self,
        tau_ff: FloatArray,
        q: FloatArray | None = None,
        dq: FloatArray | None = None,
        kp: FloatArray | None = None,
        kd: FloatArray | None = None,
    ) -> None:
        """Put this tick's command frames on the bus (joint units, node order)."""
        now = self.clock()
        self._check_period(now)
        self._seq = (self._seq + 1) & 0xFF
        self.ticks += 1
        self._check_transport()
        if self.status is BusStatus.DAMPING and not self._estop_sent:
            self._send_estop()  # the bus refused it before: retry every tick
            if not self._estop_sent:
                return
        frames = self._frames(tau_ff, q, dq, kp, kd)
        if self.heartbeat_ticks and self.ticks % self.heartbeat_ticks == 0:
            frames.append(self._next_heartbeat())
        try:
            for frame in frames:
                self.transport.send(frame)
            if self.status is BusStatus.DAMPING:
                self._damping_tick()
        except TransportError as exc:
            self._fault(fault(FaultCode.BUS_OFF, f"bus {self.name}: {exc}"))

    def _frames(self, tau_ff, q, dq, kp, kd) -> list[cf.CanFrame]:  # type: ignore[no-untyped-def]
        frames = []
        running = self.status is BusStatus.RUNNING
        for i, node in enumerate(self.nodes):
            kt = node.torque_constant
            if not running:
                self._targets[i] = None
                frames.append(self._damping_frame(i))
                continue
            iq_ff = float(tau_ff[i]) / kt
            p_gain = 0.0 if kp is None else float(kp[i]) / kt
            d_gain = 0.0 if kd is None else float(kd[i]) / kt
            has_q = q is not None and p_gain > 0.0
            q_now = float(self._q[i])
            q_t = min(node.upper, max(node.lower, float(q[i]))) if has_q else q_now  # type: ignore[index]
            vlim = node.velocity_limit
            dq_t = 0.0 if dq is None else min(vlim, max(-vlim, float(dq[i])))
            total = iq_ff + p_gain * (q_t - q_now) + d_gain * (dq_t - float(self._dq[i]))
            lim = node.current_limit
            iq_cmd = min(lim, max(-lim, iq_ff))
            for f in self._monitors[i].saturation(abs(total) > lim, self.limits, total):
                self._fault(f)
            self._targets[i] = q_t if has_q else None
            frames.append(
                cf.make_realtime_command(node.bear_id, self._seq, q_t, dq_t, iq_cmd, p_gain, d_gain)
            )
        return frames

    def collect(self) -> BusReadout:
        """Gather this tick's replies until all arrived or ``reply_timeout`` passed (each reply
        kind -- realtime, heartbeat, corrupt, late -- is handled as it arrives)."""
        got: dict[int, cf.RealtimeReply] = {}
        deadline = self.clock() + self.reply_timeout
        errors = 0
        while len(got) < len(self.nodes):
            rx = self._receive(deadline)
            if rx is None:
                break
            if rx.is_error_frame:
                errors += 1
                continue
            msg = self._parse(rx)
            if isinstance(msg, cf.HeartbeatReply):
                self.heartbeat_replies[msg.bear_id] = msg
            elif isinstance(msg, cf.RealtimeReply) and self._accepts(msg, got):
                got[msg.bear_id] = msg
        self._error_frames.append(errors)
        if sum(self._error_frames) > self.limits.max_error_frames:
            n_err = sum(self._error_frames)
            self._fault(fault(FaultCode.CAN_ERROR_FRAME, f"bus {self.name}: {n_err} error frames"))
        self._absorb(got)
        fresh = np.array([n.bear_id in got for n in self.nodes])
        return BusReadout(
            self._q.copy(),
            self._dq.copy(),
            self._tau.copy(),
            self._temp.copy(),
            self._volt.copy(),
            fresh,
        )

    def _receive(self, deadline: float) -> RxFrame | None:
        """The next frame before ``deadline``; None when none came (or the bus failed: a
        BUS_OFF fault)."""
        try:
            return self.transport.recv(max(0.0, deadline - self.clock()))
        except TransportError as exc:
            self._fault(fault(FaultCode.BUS_OFF, f"bus {self.name}: {exc}"))
            return None

    def _parse(self, rx: RxFrame) -> object:
        """The message a frame holds; None for a corrupt one (a CORRUPT_FRAME fault)."""
        try:
            return cf.parse_frame(rx.arbitration_id, rx.data)
        except cf.FrameError as exc:
            self._fault(fault(FaultCode.CORRUPT_FRAME, f"bus {self.name}: {exc}"))
            return None

    def _accepts(self, msg: cf.RealtimeReply, got: Mapping[int, cf.RealtimeReply]) -> bool:
        """Whether a realtime reply answers this tick: one of this bus's nodes, this tick's
        sequence number, its first reply (a late or second one is a fault while running)."""
        if msg.bear_id not in self._index:
            return False
        joint = self.nodes[self._index[msg.bear_id]].joint
        if msg.seq != self._seq:
            if self.status is BusStatus.RUNNING:
                self._fault(
                    fault(
                        FaultCode.STALE_REPLY,
                        f"{joint}: reply seq {msg.seq}, expected {self._seq}",
                        joint,
                        seq=msg.seq,
                    )
                )
            return False  # not running: answers to the stop's own frames
        if msg.bear_id in got:
            if self.status is BusStatus.RUNNING:
                self._fault(
                    fault(
                        FaultCode.DUPLICATE_REPLY,
                        f"{joint}: two replies to seq {msg.seq} (id conflict?)",
                        joint,
                    )
                )
            return False
        return True

    def _absorb(self, got: Mapping[int, cf.RealtimeReply]) -> None:
        running = self.status is BusStatus.RUNNING
        missed = 0
        for i, node in enumerate(self.nodes):
            mon = self._monitors[i]
            r = got.get(node.bear_id)
            if r is None:
                missed += 1
                for f in mon.missed(self.limits):
                    self._fault(f)
                continue
            self._q[i], self._dq[i] = r.position, r.velocity
            self._tau[i] = r.iq * node.torque_constant
            self._temp[i], self._volt[i] = r.temperature, r.voltage
            if running:
                for f in mon.check(r, self.limits, self._targets[i]):
                    self._fault(f)
            else:
                mon.consecutive_misses = 0
        self._miss_window.append(missed)
        total = sum(self._miss_window)
        if total > self.limits.max_window_misses:
            self._fault(
                fault(
                    FaultCode.MISSING_REPLIES,
                    f"bus {self.name}: {total} replies "
                    f"missing in the last {len(self._miss_window)} ticks",
                    missed=total,
                )
            )

    def _check_period(self, now: float) -> None:
        last, self._last_start = self._last_start, now
        limit = self.limits.max_period
        if last is None or limit is None or self.status is not BusStatus.RUNNING:
            return
        self._overruns = self._overruns + 1 if now - last > limit else 0
        if self._overruns >= self.limits.overrun_ticks:
            self._fault(
                fault(
                    FaultCode.LOOP_OVERRUN,
                    f"bus {self.name}: {self._overruns} periods over {limit * 1e3:.1f} ms",
                    period=now - last,
                )
            )

    def _check_transport(self) -> None:
        h = self.transport.health()
        if h.bus_state == "bus_off":
            self._fault(fault(FaultCode.BUS_OFF, f"bus {self.name}: controller is bus-off"))
        if h.listener_error is not None:
            why = f"bus {self.name}: a Notifier listener raised {h.listener_error}"
            self._fault(fault(FaultCode.LISTENER_ERROR, why))
        if h.notifier_alive is False:
            self._fault(fault(FaultCode.NOTIFIER_DEAD, f"bus {self.name}: Notifier thread died"))

    # ---- heartbeat ------------------------------------------------------------------------------
    def _next_heartbeat(self) -> cf.CanFrame:
        self._heartbeats = (self._heartbeats + 1) & 0xFFFF
        return cf.make_heartbeat(self._heartbeats)

    def heartbeat(self) -> set[int]:
        """Keep idle nodes alive: a broadcast HEARTBEAT (feeds every node's watchdog), then the
        replies (slow status into :attr:`heartbeat_replies`) until all answered or the reply
        deadline passed. Returns the ids that answered. Nothing is checked or faulted here: a
        node that stops answering shows in the realtime cycle."""
        counter = (self._heartbeats + 1) & 0xFFFF
        try:
            self.transport.send(self._next_heartbeat())
        except TransportError:
            return set()
        got: set[int] = set()
        deadline = self.clock() + self.reply_timeout
        while len(got) < len(self.nodes):
            try:
                rx = self.transport.recv(max(0.0, deadline - self.clock()))
            except TransportError:
                break
            if rx is None:
                break
            try:
                msg = cf.parse_frame(rx.arbitration_id, rx.data)
            except cf.FrameError:
                continue
            if isinstance(msg, cf.HeartbeatReply) and msg.counter == counter:
                self.heartbeat_replies[msg.bear_id] = msg
                got.add(msg.bear_id)
        return got

    # ---- faults and safe stop ----------------------------------------------------------------
    def _fault(self, f: BackendFault) -> None:
        if self.status is BusStatus.RUNNING:
            log.error("BEAR bus %s fault [%s]: %s -> damping", self.name, f.code, f.reason)
            self.fault_log.append(f)
            self._pending.append(f)
            self.safe_stop(f.reason)
        elif not any(p.code == f.code for p in self.fault_log):
            log.warning("BEAR bus %s (%s) [%s]: %s", self.name, self.status.value, f.code, f.reason)
            self.fault_log.append(f)
            self._pending.append(f)

    def pop_faults(self) -> list[BackendFault]:
        """Faults since the last call."""
        out, self._pending = self._pending, []
        return out

    def safe_stop(self, reason: str) -> None:
        """Damping now (damping frames + broadcast E-stop), torque off after the damping time."""
        if self.status in (BusStatus.DAMPING, BusStatus.DISABLED):
            return
        self.stop_reason = reason
        self.status = BusStatus.DAMPING
        self._damping_left = self.limits.damping_ticks
        self._estop_sent = False
        log.warning("BEAR bus %s safe stop: %s", self.name, reason)
        self._send_estop()

    def _send_estop(self) -> None:
        try:
            for i in range(len(self.nodes)):
                self.transport.send(self._damping_frame(i))
            self.transport.send(cf.make_nmt(TorqueEnable.DAMPING))
            self._estop_sent = True
        except TransportError:
            self._estop_sent = False  # retried every tick until the bus takes it

    def _damping_frame(self, i: int) -> cf.CanFrame:
        """Zero torque and velocity goals, no spring, the damping gain: what a stop sends."""
        node = self.nodes[i]
        return cf.make_realtime_command(
            node.bear_id, self._seq, self._q[i], 0.0, 0.0, 0.0, self.limits.damping_gain
        )

    def _damping_tick(self) -> None:
        self.transport.send(cf.make_nmt(TorqueEnable.DAMPING))  # reaches late-comers too
        self._damping_left -= 1
        if self._damping_left <= 0:
            # a broadcast NMT is not acknowledged: send it several times so that one lost frame
            # (a noisy bus) does not leave the nodes in damping
            for _ in range(TORQUE_OFF_REPEATS):
                self.transport.send(cf.make_nmt(TorqueEnable.OFF))
            self.status = BusStatus.DISABLED
            log.warning("BEAR bus %s: torque off after damping", self.name)
