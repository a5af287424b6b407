"""The HTTP application of ``yori-cli serve`` (FastAPI; imported only when the service starts).

No ``from __future__ import annotations`` here: FastAPI reads the endpoints' annotations at run
time to validate requests and to write the OpenAPI description.
"""

import hmac
import threading
from typing import Any

import fastapi
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from fastapi.security import HTTPAuthorizationCredentials, HTTPBearer
from pydantic import BaseModel, ConfigDict, Field

from yori.exceptions import InfeasibleError, InvalidInputError, YoriError
from yori.scheduling.service import MAX_COUNT, NotCancellable, UnknownDish, UnknownOrder

__all__ = ["OrderIn", "make_app"]


class OrderIn(BaseModel):
    """The body of ``POST /orders``."""

    model_config = ConfigDict(extra="forbid", strict=True)
    dish: str = Field(min_length=1, max_length=400, description="menu name or recipe path")
    count: int = Field(default=1, ge=1, le=MAX_COUNT, description="orders to place")


def make_app(service: Any, token: str, wake: threading.Event | None = None) -> Any:
    """The FastAPI application of ``service`` (``wake`` is set when an order arrives).

    Long because it declares every route, with its models, in one place (the API at a glance)."""
    app = fastapi.FastAPI(
        title="YORI kitchen service",
        version="1",
        description="Orders for the dual-arm cooking cell, scheduled together (CP-SAT).",
    )
    bearer = HTTPBearer(auto_error=False)

    def authorised(
        cred: HTTPAuthorizationCredentials | None = fastapi.Depends(bearer),  # noqa: B008
    ) -> None:
        if cred is None or not hmac.compare_digest(cred.credentials.encode(), token.encode()):
            what = "missing" if cred is None else "wrong"
            raise fastapi.HTTPException(
                401,
                f"{what} bearer token: send 'Authorization: Bearer <token>' with the token "
                "the service printed at start (or its --token-file / YORI_TOKEN)",
                headers={"WWW-Authenticate": "Bearer"},
            )

    @app.exception_handler(RequestValidationError)
    async def malformed(request: Any, exc: Any) -> Any:
        parts = [f"{'.'.join(str(x) for x in e['loc'])}: {e['msg']}" for e in exc.errors()]
        message = (
            f"malformed order: {'; '.join(parts)}; expected a JSON object "
            f'{{"dish": "<menu name or recipe path>", "count": 1..{MAX_COUNT}}}'
        )
        return JSONResponse(status_code=422, content={"detail": message})

    @app.exception_handler(YoriError)
    async def yori_error(request: Any, exc: Any) -> Any:
        code = 500
        if isinstance(exc, UnknownDish | UnknownOrder):
            code = 404
        elif isinstance(exc, NotCancellable):
            code = 409
        elif isinstance(exc, InvalidInputError | InfeasibleError):
            code = 422
        return JSONResponse(status_code=code, content={"detail": str(exc)})

    @app.post("/orders", status_code=201, dependencies=[fastapi.Depends(authorised)])
    def place(body: OrderIn) -> list[dict[str, Any]]:
        placed: list[dict[str, Any]] = service.place(body.dish, body.count)
        if wake is not None:
            wake.set()
        return placed

    @app.get("/orders")
    def orders() -> list[dict[str, Any]]:
        return service.orders()  # type: ignore[no-any-return]

    @app.get("/orders/{order_id}")
    def order(order_id: str) -> dict[str, Any]:
        return service.order(order_id)  # type: ignore[no-any-return]

    @app.delete("/orders/{order_id}", dependencies=[fastapi.Depends(authorised)])
    def cancel(order_id: str) -> dict[str, Any]:
        return service.cancel(order_id)  # type: ignore[no-any-return]

    @app.get("/schedule")
    def schedule() -> dict[str, Any]:
        return service.schedule()  # type: ignore[no-any-return]

    @app.get("/menu")
    def menu() -> dict[str, str]:
        return {name: str(path) for name, path in service.menu().items()}

    return app
