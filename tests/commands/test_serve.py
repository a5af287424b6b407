"""``yori-cli serve`` over HTTP: the token guards every change, malformed orders get a clear 4xx,
``yori-cli order`` / ``orders`` talk to a live server on an ephemeral port."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("ortools", reason="the scheduler needs the 'schedule' extra (ortools)")
pytest.importorskip("mujoco", reason="plan-time collision checks need the 'sim' extra")
pytest.importorskip("fastapi", reason="the service needs the 'serve' extra (fastapi)")
pytest.importorskip("uvicorn", reason="the service needs the 'serve' extra (uvicorn)")

import uvicorn

from yori.cli import main
from yori.commands._serve_app import make_app
from yori.commands.serve import _bind
from yori.scheduling.from_recipe import Dish
from yori.scheduling.service import Service
from yori.scheduling.solver import SolveOptions

ROOT = Path(__file__).resolve().parents[2]
RECIPES = ROOT / "recipes"
TOKEN = "test-token-5f1c"


@pytest.fixture(scope="module")
def url() -> Iterator[str]:
    warmup = Dish.from_recipe(RECIPES / "warmup.yaml")
    clock = time.monotonic
    t0 = clock()
    service = Service(
        [RECIPES],
        clock=lambda: clock() - t0,
        options=SolveOptions(time_limit=5.0, deterministic_limit=5.0),
        load=lambda p: warmup if p.stem == "warmup" else Dish.from_recipe(p),
    )
    sock = _bind("127.0.0.1", 0)
    server = uvicorn.Server(uvicorn.Config(make_app(service, TOKEN), log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    while not server.started:
        time.sleep(0.02)
    yield f"http://127.0.0.1:{sock.getsockname()[1]}"
    server.should_exit = True
    thread.join(10)


def _call(
    url: str, method: str = "GET", body: Any = None, token: str | None = None, raw: bytes = b""
) -> tuple[int, Any]:
    data = raw or (json.dumps(body).encode() if body is not None else None)
    req = urllib.request.Request(url, data=data, method=method)
    req.add_header("Content-Type", "application/json")
    if token is not None:
        req.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(req, timeout=60) as resp:
            return resp.status, json.loads(resp.read())
    except urllib.error.HTTPError as exc:
        return exc.code, json.loads(exc.read())


def test_changes_need_the_token(url: str) -> None:
    order = {"dish": "warmup", "count": 1}
    for token in (None, "wrong-token"):
        code, body = _call(f"{url}/orders", "POST", order, token)
        assert code == 401
        assert "bearer token" in body["detail"]
        code, body = _call(f"{url}/orders/o1", "DELETE", token=token)
        assert code == 401
    assert _call(f"{url}/orders")[1] == []  # nothing was placed


@pytest.mark.parametrize(
    ("body", "raw", "names"),
    [
        ({"dish": "warmup", "count": 0}, b"", "body.count"),
        ({"dish": "warmup", "count": "2"}, b"", "body.count"),
        ({"count": 1}, b"", "body.dish"),
        ({"dish": "warmup", "extra": 1}, b"", "body.extra"),
        (None, b"{not json", "body"),
    ],
)
def test_a_malformed_order_is_a_clear_422(url: str, body: Any, raw: bytes, names: str) -> None:
    code, out = _call(f"{url}/orders", "POST", body, TOKEN, raw)
    assert code == 422
    assert out["detail"].startswith("malformed order: ")
    assert names in out["detail"] and '"count": 1..20' in out["detail"]


def test_unknown_dish_and_order_are_404(url: str) -> None:
    code, out = _call(f"{url}/orders", "POST", {"dish": "steak_frits"}, TOKEN)
    assert code == 404 and "unknown dish 'steak_frits'" in out["detail"]
    assert "steak_frites" in out["detail"]
    code, out = _call(f"{url}/orders/o999")
    assert code == 404 and "unknown order 'o999'" in out["detail"]


def test_orders_schedule_cancel_and_openapi(url: str) -> None:
    code, placed = _call(f"{url}/orders", "POST", {"dish": "warmup", "count": 2}, TOKEN)
    assert code == 201 and [o["status"] for o in placed] == ["scheduled", "scheduled"]
    last = max(placed, key=lambda o: o["start"])
    code, one = _call(f"{url}/orders/{last['id']}")
    assert code == 200 and one["dish"] == "warmup" and one["end"] > one["start"]
    code, sched = _call(f"{url}/schedule")
    ids = {t["order"] for t in sched["tasks"]}
    assert code == 200 and {o["id"] for o in placed} <= ids
    assert sched["makespan"] >= max(o["end"] for o in placed) - 1e-9
    code, gone = _call(f"{url}/orders/{last['id']}", "DELETE", token=TOKEN)
    if code == 200:  # not started yet on the service clock
        assert gone["status"] == "cancelled"
    else:
        assert code == 409 and "cannot be cancelled" in gone["detail"]
    code, api = _call(f"{url}/openapi.json")
    assert code == 200
    assert {"/orders", "/orders/{order_id}", "/schedule"} <= set(api["paths"])
    assert {"post", "get"} <= set(api["paths"]["/orders"])


def test_order_and_orders_clis(
    url: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.delenv("YORI_TOKEN", raising=False)
    assert main(["order", "warmup", "--url", url]) == 2
    assert "401" in capsys.readouterr().err
    monkeypatch.setenv("YORI_TOKEN", TOKEN)
    assert main(["order", "warmup", "--count", "2", "--url", url, "--json"]) == 0
    placed = json.loads(capsys.readouterr().out)
    assert len(placed) == 2 and all(o["status"] == "scheduled" for o in placed)
    assert main(["order", "nosuchdish", "--url", url]) == 2
    assert "404" in capsys.readouterr().err
    assert main(["orders", "--url", url]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert {ln.split()[0] for ln in lines} >= {o["id"] for o in placed}
    assert main(["orders", "--url", "http://127.0.0.1:9"]) == 1
    assert "cannot reach the kitchen service" in capsys.readouterr().err


@pytest.mark.slow
def test_serve_cooks_an_order_in_simulation(tmp_path: Path) -> None:
    """The whole command: bind an ephemeral port, print it, cook a warmup in MuJoCo."""
    token = tmp_path / "token"
    token.write_text(TOKEN)
    env = os.environ | {"PYTHONPATH": str(ROOT / "src")}
    cmd = [sys.executable, "-m", "yori.cli", "serve", "--port", "0", "--recipes", str(RECIPES)]
    cmd += ["--token-file", str(token), "--log-dir", str(tmp_path / "logs")]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stdout is not None
        first = proc.stdout.readline()
        assert first.startswith("serving on http://127.0.0.1:"), first
        base = first.split()[2]
        code, placed = _call(f"{base}/orders", "POST", {"dish": "warmup"}, TOKEN)
        assert code == 201
        deadline = time.monotonic() + 240
        status = "scheduled"
        while status in ("scheduled", "cooking") and time.monotonic() < deadline:
            time.sleep(0.5)
            status = _call(f"{base}/orders/{placed[0]['id']}")[1]["status"]
        order = _call(f"{base}/orders/{placed[0]['id']}")[1]
        assert order["status"] == "completed", order
        assert order["run"]["simulated"] > 3.0
        assert Path(order["run"]["log"]).stat().st_size > 10_000
        lines = (tmp_path / "logs" / "schedules.jsonl").read_text().splitlines()
        assert json.loads(lines[0])["reason"].startswith("order o1")
    finally:
        proc.terminate()
        proc.wait(30)
        if proc.stdout is not None:
            proc.stdout.close()
