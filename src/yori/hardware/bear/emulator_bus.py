"""The BEAR emulator on a bus: firmware models answering YORI CAN frames, physics behind them.

:class:`EmulatedRobot` owns one :class:`~yori.hardware.bear.firmware.BearFirmware` per actuator
and any :class:`~yori.hardware.backend.Backend` as physics (MuJoCo, or
:class:`~yori.hardware.bear.plant.RigidJointPlant`), which it drives with
``JointCommand.torque(iq * K_T)``. Physics advances one period when a node that was already
commanded since the last step receives its next realtime command (so one host tick = one
physics step, whatever the frame order or losses).

Two ways onto a bus:

- :class:`SyncEmulatorBus`, a ``can.BusABC`` that answers inside ``send()``: deterministic,
  no threads; what the tests and the benchmark use (REFERENCE.md: 100 % of 1 kHz ticks under
  1 ms, where a threaded responder on ``virtual`` reached 91-95 %).
- :class:`ThreadedResponder`, answering on a real python-can bus (``virtual`` in-process,
  ``udp_multicast`` across processes) from a thread.

:class:`FaultInjector` injects bus faults into a :class:`SyncEmulatorBus`.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from yori._optional import require
from yori.hardware.backend import Backend, JointCommand
from yori.hardware.bear import can_frames as cf
from yori.hardware.bear.firmware import BearFirmware
from yori.hardware.bear.registers import Bank

can = require("can")

__all__ = ["EmulatedRobot", "FaultInjector", "SyncEmulatorBus", "ThreadedResponder"]

_NAK_OPCODE = 3


class EmulatedRobot:
    """Firmware models for ``bear_ids`` (joint i of ``plant`` = ``bear_ids[i]``) plus physics."""

    def __init__(
        self,
        plant: Backend,
        bear_ids: Sequence[int],
        torque_constants: float | Sequence[float],
        *,
        configs: Mapping[int, Mapping[str, float]] | None = None,
        extra_nodes: Iterable[BearFirmware] = (),
        watchdog_all_modes: bool = False,
    ) -> None:
        self.plant = plant
        self.bear_ids = tuple(bear_ids)
        n = len(self.bear_ids)
        self.k_t = np.broadcast_to(np.asarray(torque_constants, dtype=float), (n,)).copy()
        configs = configs or {}
        self.firmwares = [
            BearFirmware(b, config=dict(configs.get(b, {})), watchdog_all_modes=watchdog_all_modes)
            for b in self.bear_ids
        ]
        #: (firmware, joint index or None for a node without a joint, e.g. an id conflict)
        self.nodes: list[tuple[BearFirmware, int | None]] = [
            (fw, i) for i, fw in enumerate(self.firmwares)
        ] + [(fw, None) for fw in extra_nodes]
        self.lock = threading.RLock()
        self.steps = 0
        self._commanded: set[int] = set()
        self._connected = False

    @property
    def t(self) -> float:
        """Emulated time, s."""
        return self.steps * self.plant.dt

    def firmware(self, bear_id: int) -> BearFirmware:
        """The (first) firmware answering to ``bear_id``."""
        return next(fw for fw, _ in self.nodes if fw.bear_id == bear_id)

    def connect(self) -> None:
        """Start the physics and publish its state to the firmwares."""
        if self._connected:
            return
        self.plant.connect()
        st = self.plant.read_state()
        for fw, i in self.nodes:
            if i is not None:
                fw.sense(float(st.q[i]), float(st.dq[i]), 0.0, 0.0)
        self._connected = True

    def step(self) -> None:
        """One physics period with the current firmware outputs."""
        iq = np.array([fw.output_current() for fw in self.firmwares])
        self.plant.write_command(JointCommand.torque(iq * self.k_t))
        st = self.plant.read_state()
        dt = self.plant.dt
        for fw, i in self.nodes:
            if i is None:
                fw.sense(fw.s("present_position") - fw.c("homing_offset"), 0.0, 0.0, dt)
            else:
                fw.sense(float(st.q[i]), float(st.dq[i]), float(iq[i]), dt)
        self.steps += 1

    def advance(self, seconds: float) -> None:
        """Let ``seconds`` pass with no host frame: physics steps under the firmwares' present
        outputs and their watchdogs count (a silent host, an idle bus)."""
        with self.lock:
            self.connect()
            for _ in range(round(seconds / self.plant.dt)):
                self.step()
            self._commanded.clear()

    def handle(self, frame: cf.CanFrame, on_bus: Iterable[int] | None = None) -> list[cf.CanFrame]:
        """The frames the nodes on this bus (``on_bus`` ids; None = all) send in answer."""
        with self.lock:
            self.connect()
            target = frame.arbitration_id & 0xFF
            allowed = None if on_bus is None else set(on_bus)
            if target == cf.BROADCAST:
                nodes = [fw for fw, _ in self.nodes if allowed is None or fw.bear_id in allowed]
            elif allowed is None or target in allowed:
                nodes = [fw for fw, _ in self.nodes if fw.bear_id == target]
            else:
                nodes = []
            if not nodes:
                return []
            try:
                msg = cf.parse_frame(frame.arbitration_id, frame.data)
            except cf.FrameError:
                for fw in nodes:
                    fw.flags |= 0x01  # communication warning
                return []
            if isinstance(msg, cf.RealtimeCommand):
                if target in self._commanded:
                    self.step()
                    self._commanded.clear()
                self._commanded.add(target)
            return [r for fw in nodes for r in self._answer(fw, msg)]

    def _answer(self, fw: BearFirmware, msg: object) -> list[cf.CanFrame]:
        if isinstance(msg, cf.RealtimeCommand):
            fw.realtime(msg.position, msg.velocity, msg.iq, msg.kp, msg.kd)
            st = fw.stat
            return [
                cf.make_realtime_reply(
                    fw.bear_id,
                    msg.seq,
                    fw.error,
                    int(st[0x00]),
                    int(fw.cfg[0x01]) & 3,
                    fw.thermal.temperature,
                    st[0x09],
                    st[0x08],
                    st[0x07],
                    st[0x0A],
                )
            ]
        if isinstance(msg, cf.NmtCommand):
            fw.set_torque_enable(msg.torque_enable)
            return []
        if isinstance(msg, cf.Heartbeat):
            fw.heartbeat()
            return [
                cf.make_heartbeat_reply(
                    fw.bear_id,
                    msg.counter,
                    fw.error,
                    fw.torque_enable,
                    fw.mode,
                    fw.thermal.temperature,
                    fw.s("input_voltage"),
                )
            ]
        if isinstance(msg, cf.RegisterRequest):
            return [self._register(fw, msg)]
        return []

    def _register(self, fw: BearFirmware, req: cf.RegisterRequest) -> cf.CanFrame:
        op = req.op

        def reply(raw: bytes, nak: bool = False) -> cf.CanFrame:
            return cf.make_register_reply(fw.bear_id, op, req.address, req.tag, fw.error, raw, nak)

        if op is cf.RegisterOp.PING:
            major, minor, patch = fw.version
            return reply(bytes([cf.LAYOUT_VERSION, major, minor, patch]))
        if op is cf.RegisterOp.SAVE_CFG:
            fw.save()
            return reply(bytes(4))
        bank = (
            Bank.CONFIG if op in (cf.RegisterOp.READ_CFG, cf.RegisterOp.WRITE_CFG) else Bank.STATUS
        )
        found = fw.read(bank, req.address)
        if found is None:
            return reply(bytes([1, 0, 0, 0]), nak=True)
        reg = found[0]
        if op in (cf.RegisterOp.WRITE_CFG, cf.RegisterOp.WRITE_STAT):
            code = fw.write(bank, req.address, reg.decode(req.raw))
            if code:
                return reply(bytes([code, 0, 0, 0]), nak=True)
        value = fw.read(bank, req.address)
        return reply(reg.encode(value[1] if value else 0.0))


@dataclass
class FaultInjector:
    """Bus faults for :class:`SyncEmulatorBus`, keyed to the emulated time ``robot.t``."""

    seed: int = 0
    drop_probability: float = 0.0
    """Each frame (either direction) is lost with this probability."""
    silent: dict[int, tuple[float, float]] = field(default_factory=dict)
    """bear_id -> (t_start, t_end): the node neither hears nor answers."""
    stale: set[int] = field(default_factory=set)
    """The next realtime reply of these ids repeats their previous reply (old sequence)."""
    duplicate: set[int] = field(default_factory=set)
    corrupt: set[int] = field(default_factory=set)
    """The next reply of these ids is truncated."""
    bus_off_frames: int = 0
    """The controller is bus-off for the next this many transmit attempts."""
    error_frames: int = 0
    """Error frames to deliver with the next received frames."""

    def __post_init__(self) -> None:
        self.rng = np.random.default_rng(self.seed)
        self._last: dict[int, cf.CanFrame] = {}

    def is_bus_off(self) -> bool:
        return self.bus_off_frames > 0

    def is_silent(self, bear_id: int, t: float) -> bool:
        span = self.silent.get(bear_id)
        return span is not None and span[0] <= t < span[1]

    def lost(self) -> bool:
        return self.drop_probability > 0 and bool(self.rng.random() < self.drop_probability)

    def transform(self, reply: cf.CanFrame) -> list[cf.CanFrame]:
        function, node = cf.split_id(reply.arbitration_id)
        out = [reply]
        if function is cf.Function.RT_REPLY:
            previous = self._last.get(node)
            self._last[node] = reply
            if node in self.stale and previous is not None:
                self.stale.discard(node)
                out = [previous]
        if node in self.duplicate:
            self.duplicate.discard(node)
            out = out + out
        if node in self.corrupt:
            self.corrupt.discard(node)
            out = [cf.CanFrame(f.arbitration_id, f.data[:-3], f.is_fd) for f in out]
        return [f for f in out if not self.lost()]


class SyncEmulatorBus(can.BusABC):  # type: ignore[misc,name-defined]
    """A python-can bus whose ``send()`` delivers to the emulated nodes and queues their replies."""

    def __init__(
        self,
        robot: EmulatedRobot,
        node_ids: Iterable[int],
        injector: FaultInjector | None = None,
        channel: str = "emulated",
        blocking: bool = False,
        **kwargs: Any,
    ) -> None:
        self.robot = robot
        self.node_ids = tuple(node_ids)
        self.injector = injector or FaultInjector()
        self.channel_info = f"YORI BEAR emulator {channel} ids {list(self.node_ids)}"
        self._rx: deque[Any] = deque()
        self._lock = threading.Condition()
        self.blocking = blocking
        self._can_protocol = can.CanProtocol.CAN_FD
        super().__init__(channel=channel, **kwargs)

    @property
    def state(self) -> Any:
        if self.injector.is_bus_off():
            return can.BusState.ERROR
        return can.BusState.ACTIVE

    def send(self, msg: Any, timeout: float | None = None) -> None:
        t = self.robot.t
        inj = self.injector
        if inj.is_bus_off():
            inj.bus_off_frames -= 1
            raise can.CanOperationError("bus-off: transmit error counter exceeded 255")
        if inj.lost():
            return
        frame = cf.CanFrame(msg.arbitration_id, bytes(msg.data), bool(msg.is_fd))
        ids = [b for b in self.node_ids if not inj.is_silent(b, t)]
        replies = self.robot.handle(frame, ids)
        with self._lock:
            for reply in replies:
                for out in inj.transform(reply):
                    self._rx.append(
                        can.Message(
                            arbitration_id=out.arbitration_id,
                            data=out.data,
                            is_extended_id=False,
                            is_fd=out.is_fd,
                            timestamp=self.robot.t,
                        )
                    )
            self._lock.notify_all()

    def _recv_internal(self, timeout: float | None) -> tuple[Any, bool]:
        """Queued replies; empty means nothing will come (unless ``blocking``, for a Notifier)."""
        with self._lock:
            if self.blocking and not self._rx and not self.injector.error_frames:
                self._lock.wait(0.01 if timeout is None else timeout)
            if self.injector.error_frames > 0:
                self.injector.error_frames -= 1
                return can.Message(is_error_frame=True, timestamp=self.robot.t), True
            if self._rx:
                return self._rx.popleft(), True
        return None, True

    def shutdown(self) -> None:
        super().shutdown()


class ThreadedResponder:
    """Answers host frames on a python-can bus from a thread (``virtual``, ``udp_multicast``)."""

    def __init__(self, robot: EmulatedRobot, bus: Any, node_ids: Iterable[int] | None = None):
        self.robot = robot
        self.bus = bus
        self.node_ids = None if node_ids is None else tuple(node_ids)
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.error: BaseException | None = None

    def start(self) -> ThreadedResponder:
        self._thread = threading.Thread(target=self._run, name="bear-emulator", daemon=True)
        self._thread.start()
        return self

    def _run(self) -> None:
        host_functions = {
            cf.Function.NMT,
            cf.Function.RT_COMMAND,
            cf.Function.REG_REQUEST,
            cf.Function.HEARTBEAT,
        }
        try:
            while not self._stop.is_set():
                msg = self.bus.recv(0.005)
                if msg is None or msg.is_error_frame:
                    continue
                function = msg.arbitration_id >> 8
                if function not in host_functions:
                    continue
                frame = cf.CanFrame(msg.arbitration_id, bytes(msg.data), bool(msg.is_fd))
                for reply in self.robot.handle(frame, self.node_ids):
                    self.bus.send(
                        can.Message(
                            arbitration_id=reply.arbitration_id,
                            data=reply.data,
                            is_extended_id=False,
                            is_fd=reply.is_fd,
                            bitrate_switch=reply.is_fd,
                        )
                    )
        except Exception as exc:  # reported, the thread ends
            self.error = exc

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=1.0)
            self._thread = None
