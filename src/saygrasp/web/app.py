"""The web app over one ``Engine``: the page, its static files, a small JSON API and a websocket.

Every request carries the server's token, or nothing runs: ``?token=`` in the URL, an
``X-Saygrasp-Token`` header, or the cookie the page's first (tokened) load sets, so that the files the
page's modules import relatively (three.js's own ``./three.core.min.js``) are let in too. The cookie
is ``HttpOnly`` and ``SameSite=Strict``: another site's page cannot send it. A request without the
right token gets 401 (HTTP) or has its websocket closed with 1008 before it is accepted (403).

    GET  /                 the page              GET /api/state   the current state (JSON)
    GET  /static/...       its files             POST /api/say    {"text": "..."} -> 202, 409 busy
    POST /api/audio        a recording (raw body, audio/wav|flac|ogg) -> 202, 400/413/415, 409 busy
    POST /api/listening    the person began to speak: look at the table now
    POST /api/stop         halt the arm          WS  /ws          the state, then every event
"""

from __future__ import annotations

import asyncio
import json
import logging
import secrets
from importlib import resources
from pathlib import Path

import numpy as np
from fastapi import FastAPI, Request, WebSocket, WebSocketDisconnect
from fastapi.responses import HTMLResponse, Response
from fastapi.staticfiles import StaticFiles
from starlette.concurrency import run_in_threadpool
from starlette.requests import HTTPConnection
from starlette.types import ASGIApp, Receive, Scope, Send

from saygrasp.web.engine import Busy, Engine, Subscriber
from saygrasp.web.inputs import InputRefused, check_audio, check_text, save_upload

log = logging.getLogger(__name__)

COOKIE = "saygrasp_token"
HEADER = "x-saygrasp-token"
STATIC = Path(str(resources.files("saygrasp.web") / "static"))


class TokenGate:
    """ASGI middleware: a request (HTTP or websocket) without the token gets no further."""

    def __init__(self, app: ASGIApp, token: str) -> None:
        self.app = app
        self.token = token

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] in ("http", "websocket") and not self._carries_token(scope):
            if scope["type"] == "websocket":
                await send({"type": "websocket.close", "code": 1008, "reason": "token required"})
                return
            response = Response("401: this saygrasp server needs the token from the URL it printed "
                                "(http://HOST:PORT/?token=...)\n", status_code=401, media_type="text/plain")
            await response(scope, receive, send)
            return
        await self.app(scope, receive, send)

    def _carries_token(self, scope: Scope) -> bool:
        request = HTTPConnection(scope)
        offered = (request.query_params.get("token") or request.headers.get(HEADER)
                   or request.cookies.get(COOKIE) or "")
        return secrets.compare_digest(offered.encode("utf-8", "replace"), self.token.encode())


def create_app(engine: Engine, token: str) -> FastAPI:
    """The app; ``token`` is what every request must carry."""
    app = FastAPI(title="saygrasp", docs_url=None, redoc_url=None, openapi_url=None)
    app.add_middleware(TokenGate, token=token)
    app.mount("/static", StaticFiles(directory=STATIC), name="static")

    @app.get("/", response_class=HTMLResponse)
    async def page() -> HTMLResponse:
        response = HTMLResponse((STATIC / "index.html").read_text(encoding="utf-8"),
                                headers={"Cache-Control": "no-store", "Referrer-Policy": "no-referrer"})
        response.set_cookie(COOKIE, token, httponly=True, samesite="strict")
        return response

    @app.get("/api/state")
    async def state() -> Response:
        return _json(engine.snapshot())

    @app.post("/api/say")
    async def say(request: Request) -> Response:
        try:
            body = await request.json()
        except (ValueError, UnicodeDecodeError):
            return _json({"accepted": False, "message": "send JSON: {\"text\": \"pick up the red apple\"}"}, 400)
        try:
            text = check_text(body.get("text") if isinstance(body, dict) else None)
        except InputRefused as err:
            return _json({"accepted": False, "message": err.message}, err.status)
        return _submit(engine, text)

    @app.post("/api/listening")
    async def listening() -> Response:
        return _json({"looking": engine.listening()})

    @app.post("/api/audio")
    async def audio(request: Request) -> Response:
        if engine.busy:  # refuse before reading megabytes that could not run anyway
            return _json({"accepted": False, "message": "the robot is busy; wait until it is done, or press stop"}, 409)
        length = request.headers.get("content-length")
        try:
            path = await save_upload(request.stream(), request.headers.get("content-type", ""), engine.uploads,
                                     int(length) if length and length.isdigit() else None)
            seconds = await run_in_threadpool(check_audio, path)
        except InputRefused as err:
            return _json({"accepted": False, "message": err.message}, err.status)
        response = _submit(engine, path)
        if response.status_code != 202:
            path.unlink(missing_ok=True)
        else:
            response.headers["X-Audio-Seconds"] = f"{seconds:.2f}"
        return response

    @app.post("/api/stop")
    async def stop() -> Response:
        return _json({"stopped": engine.stop()})

    @app.websocket("/ws")
    async def events(ws: WebSocket) -> None:
        await ws.accept()
        sub, snapshot = engine.subscribe(asyncio.get_running_loop())
        try:
            await ws.send_text(_dumps(snapshot))
            # Two tasks for the life of the page: one reads its commands (a stop is acted on the moment
            # it arrives, whatever is being sent), one sends it the engine's events in order.
            tasks = {asyncio.create_task(_read_commands(ws, engine)), asyncio.create_task(_forward_events(ws, sub))}
            try:
                finished, _ = await asyncio.wait(tasks, return_when=asyncio.FIRST_COMPLETED)
                for task in finished:
                    if not task.cancelled() and task.exception() is not None \
                            and not isinstance(task.exception(), WebSocketDisconnect):
                        log.error("the page's connection failed", exc_info=task.exception())
            finally:
                for task in tasks:
                    task.cancel()
        except WebSocketDisconnect:
            pass  # the page left; the turn (if any) goes on, the state is kept for its return
        finally:
            engine.unsubscribe(sub)

    return app


async def _forward_events(ws: WebSocket, sub: Subscriber) -> None:
    """The engine's events, in the order it published them, to the page."""
    while True:
        await ws.send_text(_dumps(await sub.queue.get()))


async def _read_commands(ws: WebSocket, engine: Engine) -> None:
    """The page's messages on its websocket: {"type": "say", "text"}. A stop is not taken here: one way
    to stop, ``POST /api/stop`` (the page's stop button and Escape), whose answer says whether it held;
    under load the websocket test saw a "stop" message here go unanswered (1 run in 25)."""
    while True:
        try:
            msg = json.loads(await ws.receive_text())
        except (ValueError, KeyError):
            await ws.send_text(_dumps({"type": "refused", "message": "send JSON messages"}))
            continue
        except WebSocketDisconnect:
            return
        kind = msg.get("type") if isinstance(msg, dict) else None
        if kind == "stop":
            await ws.send_text(_dumps({"type": "refused", "message": "stop with POST /api/stop (the stop button): "
                                       "its answer says whether the arm was halted"}))
        elif kind == "say":
            try:
                engine.submit(check_text(msg.get("text")))
            except (InputRefused, Busy) as err:
                await ws.send_text(_dumps({"type": "refused", "message": getattr(err, "message", str(err))}))
        else:
            await ws.send_text(_dumps({"type": "refused", "message": f"unknown message type {str(kind)[:40]!r}"}))


def _submit(engine: Engine, utterance: str | Path) -> Response:
    try:
        engine.submit(utterance)
    except Busy as err:
        return _json({"accepted": False, "message": str(err)}, 409)
    return _json({"accepted": True}, 202)


def _default(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"{type(value).__name__} is not JSON")


def _dumps(msg: dict) -> str:
    return json.dumps(msg, default=_default, ensure_ascii=False)


def _json(body: dict, status: int = 200) -> Response:
    return Response(_dumps(body), status_code=status, media_type="application/json")
