"""yori.telemetry: the MCAP run log -- channel schemas, writer, reader, limit check, plots.

Writing::

    from yori.telemetry import RunLog
    with RunLog("run.mcap", backend.joint_names) as log:
        log.joint_state(backend.read_state())

Reading::

    from yori.telemetry import check_joint_limits, read_log
    log = read_log("run.mcap")
    log.steps, log.events, log.joints.q, check_joint_limits(log, load_description())

``mcap`` and ``matplotlib`` are imported only when a log is opened or plotted.
"""

from yori.telemetry.limits import LimitViolation, check_joint_limits
from yori.telemetry.reader import LogReadError, LogScanner, read_log
from yori.telemetry.records import (
    ApplianceRecord,
    EventRecord,
    FaultRecord,
    JointSeries,
    LogData,
    LogMessage,
    PoseSeries,
    StepOutcome,
    StepRecord,
)
from yori.telemetry.schemas import CHANNELS, ChannelSpec, EventKind, validate_message
from yori.telemetry.writer import RunLog, RunLogError

__all__ = [
    "CHANNELS",
    "ApplianceRecord",
    "ChannelSpec",
    "EventKind",
    "EventRecord",
    "FaultRecord",
    "JointSeries",
    "LimitViolation",
    "LogData",
    "LogMessage",
    "LogReadError",
    "LogScanner",
    "PoseSeries",
    "RunLog",
    "RunLogError",
    "StepOutcome",
    "StepRecord",
    "check_joint_limits",
    "read_log",
    "validate_message",
]
