"""What ``yori-cli log info`` prints: :func:`summarize` (JSON-ready dict) and :func:`format_summary`."""

from __future__ import annotations

from typing import Any

from yori.exceptions import UnknownNameError
from yori.robot.description import RobotDescription
from yori.telemetry.limits import check_joint_limits
from yori.telemetry.records import LogData
from yori.telemetry.text import shown

__all__ = ["format_summary", "summarize"]


def summarize(log: LogData, description: RobotDescription | None = None) -> dict[str, Any]:
    """Duration, channels with counts and rates, steps, faults, limit check, final status.

    ``description``: check joint limits against it (skipped, with the reason, when the log's
    joints are not the description's).

    Long because it prints the summary's sections in order, each a few lines.
    """
    run = dict(log.run or {})
    duration = log.duration
    channels = [
        {"topic": topic, "messages": n, "rate_hz": _rate(topic, n, log.spans.get(topic))}
        for topic, n in sorted(log.counts.items())
    ]
    steps = [
        {
            "id": s.step_id,
            "name": s.name,
            "source": s.source,
            "arms": list(s.arms),
            "outcome": s.outcome.value,
            "start": s.start,
            "duration": s.duration,
            "attempts": s.attempts,
            "retries": s.retries,
            "message": s.message,
        }
        for s in log.steps
    ]
    faults = [{"t": f.t, "joint": f.joint, "code": f.code, "reason": f.reason} for f in log.faults]
    limits: dict[str, Any] = {"checked": False, "violations": [], "reason": "no description"}
    if len(log.joints) == 0:
        limits["reason"] = "the log holds no joint samples"
    elif description is not None:
        try:
            violations = check_joint_limits(log, description)
        except UnknownNameError as exc:
            limits["reason"] = str(exc)
        else:
            limits = {
                "checked": True,
                "reason": None,
                "violations": [
                    {
                        "joint": v.joint,
                        "kind": v.kind.value,
                        "t_start": v.t_start,
                        "t_end": v.t_end,
                        "t_peak": v.t_peak,
                        "value": v.value,
                        "limit": v.limit,
                        "step_id": v.step_id,
                    }
                    for v in violations
                ],
            }
    return {
        "path": str(log.path),
        "complete": log.complete,
        "error": log.error,
        "status": log.status,
        "reason": log.reason,
        "joint_samples": len(log.joints),
        "recipe": run.get("recipe"),
        "backend": run.get("backend"),
        "yori_version": run.get("yori_version"),
        "git_sha": run.get("git_sha"),
        "start_time": run.get("start_time"),
        "t_range": list(log.t_range) if log.t_range else None,
        "duration": duration,
        "channels": channels,
        "steps": steps,
        "faults": faults,
        "limits": limits,
    }


_EVENTFUL = frozenset({"/events", "/faults", "/run", "/plan", "/report"})


def _rate(topic: str, n: int, span: tuple[float, float] | None) -> float | None:
    """Mean rate of a sampled channel with at least 10 messages (else no meaningful rate)."""
    if topic in _EVENTFUL or n < 10 or span is None or span[1] <= span[0]:
        return None
    return (n - 1) / (span[1] - span[0])


def _s(x: float | None) -> str:
    return "-" if x is None else f"{x:.3f}"


def format_summary(s: dict[str, Any]) -> str:
    """Human-readable text of :func:`summarize`'s result; text from the log is printed with
    control and invisible characters escaped (:func:`~yori.telemetry.text.shown`)."""
    return shown(_format(s))


def _format(s: dict[str, Any]) -> str:
    lines = [f"{s['path']}: {s['status']}, {s['duration']:.3f} s"]
    if s.get("reason"):
        lines.append(f"  reason: {s['reason']}")
    if not s["complete"]:
        lines.append(f"  file not finished by its writer: {s['error'] or 'no summary section'}")
    meta = [
        f"{k} {s[k]}"
        for k in ("recipe", "backend", "yori_version", "git_sha", "start_time")
        if s[k]
    ]
    if meta:
        lines.append("  " + ", ".join(meta))
    lines.append("channels:")
    for c in s["channels"]:
        rate = f"{c['rate_hz']:9.1f} Hz" if c["rate_hz"] is not None else " " * 12
        lines.append(f"  {c['topic']:28s} {c['messages']:9d} {rate}")
    if s["steps"]:
        lines.append("steps:")
        for st in s["steps"]:
            arms = ",".join(st["arms"]) or "-"
            extra = (
                f" (attempts {st['attempts']}, retries {st['retries']})" if st["retries"] else ""
            )
            where = f"  {st['source']}" if st["source"] else ""
            msg = f"  {st['message']}" if st["message"] and st["outcome"] != "succeeded" else ""
            lines.append(
                f"  {st['id']:24s} {st['name'] or '':12s} {arms:10s} {st['outcome']:10s} "
                f"start {_s(st['start'])} s  took {_s(st['duration'])} s{extra}{where}{msg}"
            )
    lines.append(f"faults: {len(s['faults'])}")
    for f in s["faults"]:
        lines.append(f"  t={f['t']:.3f} s  {f['joint'] or '-'}  {f['code']}: {f['reason']}")
    lim = s["limits"]
    if not lim["checked"]:
        lines.append(f"joint limits: not checked ({lim['reason']})")
    elif not lim["violations"]:
        lines.append("joint limits: every joint stayed within its limits")
    else:
        lines.append(f"joint limits: {len(lim['violations'])} violation(s)")
        for v in lim["violations"]:
            step = f" in step {v['step_id']}" if v["step_id"] else ""
            lines.append(
                f"  {v['joint']}: {v['kind']} {v['value']:.4g} beyond {v['limit']:.4g} "
                f"at t={v['t_peak']:.3f} s{step}"
            )
    return "\n".join(lines)
