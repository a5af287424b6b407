"""``yori-cli order`` and ``yori-cli orders``: clients of the kitchen service (``yori-cli serve``).

Usage::

    yori-cli order steak_frites --count 2 [--url http://127.0.0.1:8765] [--token-file FILE]
    yori-cli orders [--json]

``order`` places orders (``POST /orders``, with the bearer token from ``--token-file`` or
``$YORI_TOKEN``) and prints each with its scheduled start and end; ``orders`` lists every order
and its status (``GET /orders``). Exit codes: 0 done, 2 refused by the service (no or wrong
token, a malformed order, an unknown dish: its message is printed), 1 the service cannot be
reached or failed.
"""

from __future__ import annotations

import argparse
import json
import os
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any

from yori.exceptions import InvalidInputError, YoriError

__all__ = ["register", "request"]

DEFAULT_URL = "http://127.0.0.1:8765"


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument("--url", default=os.environ.get("YORI_URL", DEFAULT_URL), help="service address")
    p.add_argument("--token-file", type=Path, help="file holding the bearer token")
    p.add_argument("--json", action="store_true", help="print the service's JSON")


def register(sub: Any) -> None:
    p = sub.add_parser("order", help="place orders with the kitchen service (yori-cli serve)")
    p.add_argument("dish", help="a dish of the service's menu, or a recipe path it allows")
    p.add_argument("--count", type=int, default=1, help="how many (default 1)")
    _common(p)
    p.set_defaults(func=_order)
    q = sub.add_parser("orders", help="list the kitchen service's orders and their status")
    _common(q)
    q.set_defaults(func=_orders)


def _token(token_file: Path | None) -> str | None:
    if token_file is not None:
        try:
            return token_file.read_text(encoding="utf-8").strip()
        except OSError as exc:
            raise InvalidInputError(f"--token-file {token_file}: {exc.strerror}") from exc
    return os.environ.get("YORI_TOKEN", "").strip() or None


def request(
    url: str, method: str = "GET", body: Any = None, token: str | None = None, timeout: float = 120
) -> Any:
    """One JSON request to the service; a 4xx becomes :class:`InvalidInputError` with the
    service's message, anything else that fails a :class:`YoriError`."""
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(url, data=data, method=method)
    req.add_header("Accept", "application/json")
    if data is not None:
        req.add_header("Content-Type", "application/json")
    if token:
        req.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(req, timeout=timeout) as resp:
            return json.loads(resp.read() or b"null")
    except urllib.error.HTTPError as exc:
        try:
            detail = json.loads(exc.read()).get("detail", exc.reason)
        except (ValueError, AttributeError):
            detail = exc.reason
        cls = InvalidInputError if 400 <= exc.code < 500 else YoriError
        raise cls(f"{method} {url}: {exc.code}: {detail}") from None
    except (urllib.error.URLError, OSError) as exc:
        reason = getattr(exc, "reason", exc)
        raise YoriError(
            f"cannot reach the kitchen service at {url}: {reason}; start it with "
            "`yori-cli serve` or give its address with --url"
        ) from None


def _line(o: dict[str, Any]) -> str:
    when = "-" if o.get("start") is None else f"{o['start']:.1f}-{o['end']:.1f} s"
    run = o.get("run") or {}
    done = f"  ({run['simulated']:.1f} s simulated, log {run['log']})" if run.get("log") else ""
    why = f"  {run['reason']}" if run.get("reason") else ""
    return f"{o['id']:<5} {o['dish']:<22} {o['status']:<10} {when}{done}{why}"


def _order(args: argparse.Namespace) -> int:
    if args.count < 1:
        raise InvalidInputError(f"--count {args.count}: give 1 or more")
    base = args.url.rstrip("/")
    placed = request(
        f"{base}/orders", "POST", {"dish": args.dish, "count": args.count}, _token(args.token_file)
    )
    if args.json:
        print(json.dumps(placed, indent=2))
    else:
        for o in placed:
            print(_line(o))
    return 0


def _orders(args: argparse.Namespace) -> int:
    base = args.url.rstrip("/")
    listed = request(f"{base}/orders", token=_token(args.token_file))
    if args.json:
        print(json.dumps(listed, indent=2))
        return 0
    if not listed:
        print("no orders yet")
    for o in listed:
        print(_line(o))
    return 0
