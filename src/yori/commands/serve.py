"""``yori-cli serve``: the kitchen service -- orders over HTTP/JSON, scheduled and cooked.

Usage::

    yori-cli serve [--host 127.0.0.1] [--port 8765] [--recipes recipes] [--token-file FILE]

The API (OpenAPI description at ``/openapi.json``, browsable at ``/docs``):

* ``POST /orders`` ``{"dish": "steak_frites", "count": 2}`` -- place orders (token),
* ``GET /orders``, ``GET /orders/{id}`` -- status (scheduled, cooking, completed, ...),
* ``DELETE /orders/{id}`` -- cancel an order none of whose tasks has started (token),
* ``GET /schedule`` -- the current schedule and the history of re-solves,
* ``GET /menu`` -- the dishes the service knows.

Anything that changes state needs ``Authorization: Bearer <token>``; the token is read from
``--token-file`` or ``$YORI_TOKEN``, else generated and printed at start. Without it or with a
wrong one: 401. A malformed order: 422 with a message naming the field; an unknown dish or
order: 404; cancelling a started order: 409; a recipe that does not plan: 422.

The cell runs in simulation: a worker cooks the orders one after the other in the schedule's
order, each in a fresh MuJoCo kitchen after the plan-time checks of ``yori-cli execute``
(static level, every skill planned), its MCAP log in ``--log-dir``
(:mod:`yori.scheduling.execution`); ``--no-cook`` only schedules. Each (re)schedule is appended
to ``--log-dir/schedules.jsonl``. The service clock is wall time since start (times
``--speed``): tasks scheduled before it, and every task of an order being cooked, are frozen
when an order arrives. FastAPI + uvicorn (extra ``serve``): a validated, self-describing API for
a few lines; the stdlib's http.server has neither request validation nor OpenAPI.
"""

from __future__ import annotations

import argparse
import os
import secrets
import socket
import sys
import threading
import time
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError, MissingExtraError

__all__ = ["register"]

DEFAULT_PORT = 8765


def register(sub: Any) -> None:
    p = sub.add_parser(
        "serve",
        help="run the kitchen service: take orders over HTTP/JSON, schedule and cook them",
        description="Accept orders over HTTP/JSON (OpenAPI at /openapi.json), schedule them "
        "together and cook them in the simulated cell.",
    )
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help="port (0: any free one)")
    p.add_argument(
        "--recipes",
        type=Path,
        action="append",
        metavar="DIR",
        help="directory of recipes the service may cook (repeatable; default ./recipes)",
    )
    p.add_argument("--token-file", type=Path, help="file holding the bearer token")
    p.add_argument("--log-dir", type=Path, default=Path("runs/service"), help="logs go here")
    p.add_argument("--no-cook", action="store_true", help="schedule only, do not execute")
    p.add_argument("--speed", type=float, default=1.0, help="service clock per wall second")
    p.add_argument("--time-limit", type=float, default=5.0, help="solver limit per solve (s)")
    p.set_defaults(func=_run)


def read_token(token_file: Path | None) -> tuple[str, bool]:
    """(token, generated): from the file, else ``$YORI_TOKEN``, else a new random one."""
    if token_file is not None:
        try:
            token = token_file.read_text(encoding="utf-8").strip()
        except OSError as exc:
            raise InvalidInputError(f"--token-file {token_file}: {exc.strerror}") from exc
        if len(token) < 8:
            raise InvalidInputError(f"--token-file {token_file}: give a token of 8+ characters")
        return token, False
    env = os.environ.get("YORI_TOKEN", "").strip()
    if env:
        return env, False
    return secrets.token_urlsafe(24), True


def _static_checks(plan: Any) -> None:
    """The static level's plan checks, as ``yori-cli execute`` runs them."""
    from yori.engine.validation.static_checks import static_checks
    from yori.schemas.diagnostics import DiagnosticsError, Severity

    errors = [d for d in static_checks(plan) if d.severity is Severity.ERROR]
    if errors:
        raise DiagnosticsError(tuple(errors))


def cook(service: Any, log_dir: Path, wake: threading.Event, stop: threading.Event) -> None:
    """The worker: cook the next order of the schedule until ``stop`` is set."""
    from yori.scheduling.execution import OrderRun, execute_order

    while not stop.is_set():
        job = service.take()
        if job is None:
            wake.wait(0.5)
            wake.clear()
            continue
        oid, recipe = job
        try:
            run = execute_order(recipe, oid, log_dir, checks=_static_checks)
        except Exception as exc:  # a fault of the run: the order fails, the service goes on
            run = OrderRun(oid, recipe.stem, "failed", reason=f"{type(exc).__name__}: {exc}")
        service.finished(oid, run)
        print(f"{oid}: {run.dish} {run.status} ({run.simulated:.1f} s simulated)", flush=True)


def _run(args: argparse.Namespace) -> int:
    from yori.scheduling.service import Service
    from yori.scheduling.solver import SolveOptions

    try:
        import uvicorn

        from yori.commands._serve_app import make_app
    except ImportError as exc:  # fastapi or uvicorn
        raise MissingExtraError(getattr(exc, "name", None) or "fastapi", "serve") from exc
    if args.speed <= 0 or args.time_limit <= 0:
        raise InvalidInputError("--speed and --time-limit: give positive numbers")
    dirs = args.recipes or [Path("recipes")]
    for d in dirs:
        if not d.is_dir():
            raise InvalidInputError(f"--recipes {d}: not a directory of recipe files")
    token, generated = read_token(args.token_file)
    t0 = time.monotonic()
    service = Service(
        dirs,
        clock=lambda: (time.monotonic() - t0) * args.speed,
        options=SolveOptions(time_limit=args.time_limit, deterministic_limit=args.time_limit),
        log=args.log_dir / "schedules.jsonl",
        notify=_print_schedule,
    )
    sock = _bind(args.host, args.port)
    wake, stop = threading.Event(), threading.Event()
    app = make_app(service, token, wake)
    host, port = sock.getsockname()[:2]
    print(f"serving on http://{host}:{port} (API description: /openapi.json)", flush=True)
    if generated:
        print(f"token: {token}", flush=True)
    worker = None
    if not args.no_cook:
        worker = threading.Thread(target=cook, args=(service, args.log_dir, wake, stop))
        worker.daemon = True
        worker.start()
    server = uvicorn.Server(uvicorn.Config(app, log_level="warning"))
    try:
        server.run(sockets=[sock])
    finally:
        stop.set()
        sock.close()
    print("service stopped", file=sys.stderr)
    return 0


def _print_schedule(entry: dict[str, Any]) -> None:
    frozen = len(entry["frozen"])
    print(
        f"[{entry['now']:.1f} s] {entry['reason']}: makespan {entry['makespan']:.1f} s "
        f"({entry['status']}, {frozen} started task(s) kept, solved in {entry['solve_time']:.2f} s)",
        flush=True,
    )


def _bind(host: str, port: int) -> socket.socket:
    if not 0 <= port <= 65535:
        raise InvalidInputError(f"--port {port}: give 0 (any free port) to 65535")
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((host, port))
    except OSError as exc:
        sock.close()
        raise InvalidInputError(
            f"--host {host} --port {port}: cannot bind: {exc.strerror}"
        ) from exc
    sock.listen(64)
    return sock
