"""BEAR actuators: register model, RS-485 codec, YORI's CAN frame layout, transports, driver,
emulator and the ``bear`` backend."""

from yori.hardware.bear.registers import Bank, ErrorBit, Mode, Register, TorqueEnable, lookup

__all__ = ["Bank", "ErrorBit", "Mode", "Register", "TorqueEnable", "lookup"]
