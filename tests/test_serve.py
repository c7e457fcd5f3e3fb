"""saygrasp serve: the web front end over a session.

Fast tests drive the FastAPI app through Starlette's TestClient over a FakeSession (no models; it
emits the session's events): the token on every kind of request, the upload checks, one turn at a
time, stop, the fan-out to two pages and the state a reconnecting page is sent. One slow test runs
the real session (demo scene, real-time pace) through the app: views while the arm moves, then stop.
The browser test (headless Chromium, the real server) is tests/test_serve_browser.py.
"""

from __future__ import annotations

import io
import socket
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from saygrasp.app.session import TurnResult
from saygrasp.cli.main import main
from saygrasp.web import encode
from saygrasp.web.answers import answers_for
from saygrasp.web.app import create_app
from saygrasp.web.engine import Engine
from saygrasp.web.inputs import MAX_UPLOAD_BYTES

TOKEN = "test-token-abc"
DEMO = Path(__file__).resolve().parents[1] / "src" / "saygrasp" / "assets" / "demo_scene.yaml"
SPOKEN = DEMO.parent / "demo_command.wav"  # a recorded command
CANDIDATES = [{"proposal": 1, "position": [0.5, -0.15, 0.04]}, {"proposal": 2, "position": [0.5, 0.16, 0.04]}]


HOLD_LIMIT_S = 60.0  # a fake motion that is never stopped ends (as moved) rather than hang the suite; long,
# because a 10 s limit ran out once under a loaded CI machine (stop 25) and the stop then found no turn


class FakeSession:
    """What web.engine needs of app.session.Session, without models: the events of a turn, the
    dialogue of the demo scene (asked back, then the left one), and a motion that waits to be
    stopped when ``hold`` is set."""

    def __init__(self, hold: bool = False) -> None:
        self.hold = hold
        self.turns = 0
        self.utterances: list = []
        self.threads: set[int] = set()
        self.stopped = threading.Event()
        self.release = threading.Event()
        self.upload_existed: list[bool] = []
        self.closed = False
        self.begin = threading.Event()  # cleared: the turn waits here before it starts, as a slow thread would
        self.begin.set()
        self.moved = False
        self.looks = 0
        self.hold_ends: list[str] = []  # how each held motion ended, for the failure message

    def preload(self, speech: bool = False) -> float:
        self.threads.add(threading.get_ident())
        return 0.0

    def render_view(self) -> dict:
        self.threads.add(threading.get_ident())
        depth = np.full((48, 64), 1.0, dtype=np.float32)
        depth[:, :8] = 0.0
        return {"rgb": np.full((48, 64, 3), 30 * self.turns % 255, dtype=np.uint8), "depth": depth}

    def resume(self) -> None:
        self.stopped.clear()

    def listening(self) -> None:
        self.threads.add(threading.get_ident())
        self.looks += 1

    def turn(self, utterance, on_event=None, resume=True) -> TurnResult:
        self.threads.add(threading.get_ident())
        assert self.begin.wait(HOLD_LIMIT_S)
        if resume:  # as app.session does
            self.resume()
        self.turns += 1
        self.utterances.append(utterance)
        emit = on_event or (lambda kind, data: None)
        emit("turn_start", {"turn": self.turns, "utterance": str(utterance)})  # as app.session does
        if isinstance(utterance, Path):
            emit("stage", {"stage": "speech"})
            self.upload_existed.append(utterance.is_file())
            text = "pick up the red apple"
        else:
            text = utterance
        emit("heard", {"text": text})
        emit("stage", {"stage": "language"})
        emit("command", {"command": {"action": "pick", "target": {"head": "apple"}, "status": "ok"}})
        emit("stage", {"stage": "perception"})
        mask = np.zeros((48, 64), dtype=bool)
        mask[10:20, 10:20] = True
        emit("perception", {"mask": mask, "scene_points": np.random.default_rng(0).random((500, 3)),
                            "target_points": np.ones((5, 3)), "box": {"T_world_obj": np.eye(4), "center": [0, 0, 0.035], "extents": [0.07] * 3},
                            "grasp": {"T_world_tcp": np.eye(4), "opening": 0.08}})
        emit("view", {**self.render_view(), "sim_time": 0.2})
        emit("stage", {"stage": "execution"})  # as app.session does before the arm moves
        if self.hold:  # "the arm moves" until stopped or released; at most HOLD_LIMIT_S, then it has moved
            began = time.monotonic()
            while not (self.stopped.is_set() or self.release.wait(0.01)) and time.monotonic() < began + HOLD_LIMIT_S:
                pass
            how = "stopped" if self.stopped.is_set() else "released" if self.release.is_set() else "ran out"
            self.hold_ends.append(f"{how} after {time.monotonic() - began:.2f} s")
        if self.stopped.is_set():
            return TurnResult(turn=self.turns, heard=text, status="stopped", reason="stopped")
        self.moved = True
        if text == "pick up the red apple":
            return TurnResult(turn=self.turns, heard=text, status="asked", question="which red apple do you mean?",
                              candidates=CANDIDATES)
        return TurnResult(turn=self.turns, heard=text, status="success", holding="apple")

    def stop(self) -> None:
        self.stopped.set()

    def close(self) -> None:
        self.closed = True


@pytest.fixture
def served():
    """(client with the token, engine, session); the engine is closed after the test."""
    session = FakeSession()
    engine = Engine(session)
    engine.start()
    client = TestClient(create_app(engine, TOKEN))
    yield client, engine, session
    engine.close()


def _wait_idle(engine: Engine, timeout: float = 10.0) -> None:
    end = time.monotonic() + timeout
    while engine.busy and time.monotonic() < end:
        time.sleep(0.01)
    assert not engine.busy


def _auth(path: str) -> str:
    return f"{path}{'&' if '?' in path else '?'}token={TOKEN}"


def _wav(seconds: float, rate: int = 16000) -> bytes:
    t = np.arange(int(seconds * rate)) / rate
    buf = io.BytesIO()
    sf.write(buf, (0.3 * np.sin(2 * np.pi * 220 * t)).astype(np.float32), rate, format="WAV", subtype="PCM_16")
    return buf.getvalue()


def _stop_holds(client, session: FakeSession) -> None:
    """POST /api/stop while the fake arm is held: it must find the turn and halt it."""
    sent = time.monotonic()
    answer = client.post(_auth("/api/stop")).json()
    took = time.monotonic() - sent
    assert answer == {"stopped": True}, \
        f"the stop found no turn; it took {took:.2f} s to answer; held motions ended: {session.hold_ends}"


def _moving(ws) -> list[dict]:
    """Until the turn's motion is under way: its "execution" stage. Not a "view": a page a few
    messages behind skips views (``engine.VIEW_BACKLOG``), and then waited out the whole hold."""
    seen = []
    for _ in range(50):
        seen.append(ws.receive_json())
        if seen[-1]["type"] == "stage" and seen[-1].get("stage") == "execution":
            return seen
    raise AssertionError(f"no execution stage in {[m['type'] for m in seen]}")


def _until(ws, kind: str, limit: int = 50) -> list[dict]:
    seen = []
    for _ in range(limit):
        seen.append(ws.receive_json())
        if seen[-1]["type"] == kind:
            return seen
    raise AssertionError(f"no {kind!r} in {[m['type'] for m in seen]}")


# -- the token ---------------------------------------------------------------------------------

@pytest.mark.parametrize("path", ["/", "/static/app.js", "/static/vendor/three.core.min.js", "/api/state"])
def test_every_get_needs_the_token(served, path):
    client, _, _ = served
    assert client.get(path).status_code == 401
    assert client.get(f"{path}?token=wrong").status_code == 401
    assert client.get(path, headers={"X-Saygrasp-Token": "wrong"}).status_code == 401
    assert client.get(_auth(path)).status_code == 200
    assert client.get(path, headers={"X-Saygrasp-Token": TOKEN}).status_code == 200


def test_a_post_without_the_token_runs_nothing(served):
    client, engine, session = served
    for path, body in (("/api/say", {"text": "pick up the red apple"}), ("/api/stop", {})):
        assert client.post(path, json=body).status_code == 401
    assert client.post("/api/audio?token=nope", content=_wav(1.0), headers={"Content-Type": "audio/wav"}).status_code == 401
    assert session.turns == 0 and not session.stopped.is_set()


def test_the_page_sets_a_cookie_its_module_imports_carry(served):
    client, _, _ = served
    page = client.get(_auth("/"))
    assert page.status_code == 200 and "importmap" in page.text
    cookie = page.cookies.get("saygrasp_token")
    assert cookie == TOKEN and "httponly" in page.headers["set-cookie"].lower()
    assert "samesite=strict" in page.headers["set-cookie"].lower()
    # three.module.min.js imports ./three.core.min.js without a query: the cookie lets it in
    fresh = TestClient(client.app)
    assert fresh.get("/static/vendor/three.core.min.js").status_code == 401
    fresh.cookies.set("saygrasp_token", "wrong")
    assert fresh.get("/static/vendor/three.core.min.js").status_code == 401
    fresh.cookies.set("saygrasp_token", TOKEN)
    assert fresh.get("/static/vendor/three.core.min.js").status_code == 200


def test_the_websocket_needs_the_token(served):
    client, _, _ = served
    for path in ("/ws", "/ws?token=wrong"):
        with pytest.raises(WebSocketDisconnect) as refused:
            with client.websocket_connect(path):
                pass
        assert refused.value.code == 1008
    with client.websocket_connect(_auth("/ws")) as ws:
        assert ws.receive_json()["type"] == "state"


# -- turns, one at a time --------------------------------------------------------------------------

def test_a_typed_turn_is_fanned_out_to_two_pages(served):
    client, engine, session = served
    with client.websocket_connect(_auth("/ws")) as a, client.websocket_connect(_auth("/ws")) as b:
        assert a.receive_json()["type"] == b.receive_json()["type"] == "state"
        assert client.post(_auth("/api/say"), json={"text": "pick up the red apple"}).status_code == 202
        seen_a, seen_b = _until(a, "done"), _until(b, "done")
    assert [m["type"] for m in seen_a] == [m["type"] for m in seen_b]
    kinds = {m["type"] for m in seen_a}
    assert {"turn_start", "stage", "heard", "command", "perception", "view", "done"} <= kinds
    heard = next(m for m in seen_a if m["type"] == "heard")
    assert heard["text"] == "pick up the red apple"
    perception = next(m for m in seen_a if m["type"] == "perception")
    assert perception["mask"].startswith("data:image/png;base64,") and perception["n_scene"] == 500
    assert perception["box"]["extents"] == [0.07] * 3 and perception["box"]["center"] == [0, 0, 0.035]
    assert perception["grasp"]["opening"] == 0.08 and len(perception["grasp"]["T_world_tcp"]) == 4
    done = seen_a[-1]["result"]
    assert done["status"] == "asked" and done["question"] == "which red apple do you mean?"
    assert [a["say"] for a in done["answers"]] == ["the left one", "the right one", "cancel"]
    # every call on the session ran on the engine's one thread, never the server's
    assert len(session.threads) == 1 and threading.get_ident() not in session.threads


def test_a_command_while_the_arm_moves_is_refused_and_stop_reaches_the_session(served):
    client, engine, session = served
    session.hold = True
    with client.websocket_connect(_auth("/ws")) as ws:
        ws.receive_json()
        assert client.post(_auth("/api/say"), json={"text": "pick up the can"}).status_code == 202
        _moving(ws)
        busy = client.post(_auth("/api/say"), json={"text": "pick up the banana"})
        assert busy.status_code == 409 and "busy" in busy.json()["message"]
        busy_audio = client.post(_auth("/api/audio"), content=_wav(1.0), headers={"Content-Type": "audio/wav"})
        assert busy_audio.status_code == 409
        ws.send_json({"type": "say", "text": "pick up the banana"})
        assert "busy" in _until(ws, "refused")[-1]["message"]
        _stop_holds(client, session)
        done = _until(ws, "done")[-1]["result"]
    assert done["status"] == "stopped"
    assert session.utterances == ["pick up the can"]  # never queued, never interleaved
    session.hold = False
    assert client.post(_auth("/api/say"), json={"text": "the left one"}).status_code == 202
    _wait_idle(engine)
    assert engine.snapshot()["history"][-1]["status"] == "success"


def test_a_stop_on_the_websocket_points_to_the_one_stop(served):
    """One way to stop, whose answer says whether it held: POST /api/stop. A "stop" message on the
    websocket is refused, saying so, and the HTTP stop halts the turn."""
    client, engine, session = served
    session.hold = True
    with client.websocket_connect(_auth("/ws")) as ws:
        ws.receive_json()
        ws.send_json({"type": "say", "text": "pick up the can"})
        _moving(ws)
        ws.send_json({"type": "stop"})
        _stop_holds(client, session)
        seen = _until(ws, "done")
    assert seen[-1]["result"]["status"] == "stopped"
    assert any(m["type"] == "refused" and "POST /api/stop" in m["message"] for m in seen)


def test_a_stop_sent_before_the_turn_begins_still_stops_it(served):
    """The stop comes while the engine thread has not yet started the turn (whose start resumes the
    driver): it must hold for that turn, not be undone by it."""
    client, engine, session = served
    session.hold = True
    session.begin.clear()
    with client.websocket_connect(_auth("/ws")) as ws:
        ws.receive_json()
        assert client.post(_auth("/api/say"), json={"text": "pick up the can"}).status_code == 202  # taken
        _stop_holds(client, session)
        assert _until(ws, "stopping")
        session.begin.set()
        assert _until(ws, "done")[-1]["result"]["status"] == "stopped"
    assert not session.moved


def test_a_page_that_left_mid_motion_gets_the_state_when_it_returns(served):
    client, engine, session = served
    session.hold = True
    with client.websocket_connect(_auth("/ws")) as ws:
        ws.receive_json()
        client.post(_auth("/api/say"), json={"text": "pick up the can"})
        _moving(ws)
    # the page is gone; the turn goes on
    with client.websocket_connect(_auth("/ws")) as ws:
        state = ws.receive_json()
        assert state["busy"] and state["turn"]["turn"] == 1 and state["turn"]["heard"] == "pick up the can"
        assert state["view"]["rgb"].startswith("data:image/jpeg;base64,") and state["perception"]["box"]
    session.release.set()
    _wait_idle(engine)
    with client.websocket_connect(_auth("/ws")) as ws:
        state = ws.receive_json()
    assert not state["busy"] and [h["heard"] for h in state["history"]] == ["pick up the can"]
    assert state["history"][0]["status"] == "success"


# -- what the browser sends ------------------------------------------------------------------------

def test_text_that_is_not_a_command_is_refused(served):
    client, _, session = served
    for body in ({"text": ""}, {"text": "x" * 501}, {"text": "pick\x00up"}, {"nope": 1}, ["list"]):
        answer = client.post(_auth("/api/say"), json=body)
        assert answer.status_code == 400 and answer.json()["accepted"] is False, body
    assert client.post(_auth("/api/say"), content=b"\xff\xfe not json").status_code == 400
    assert session.turns == 0


def test_uploads_are_checked_and_the_session_goes_on(served):
    client, engine, session = served
    post = lambda body, kind="audio/wav": client.post(_auth("/api/audio"), content=body, headers={"Content-Type": kind})  # noqa: E731
    too_big = post(b"RIFF" + b"\0" * MAX_UPLOAD_BYTES)
    assert too_big.status_code == 413 and "10 MB" in too_big.json()["message"]
    corrupt = post(b"RIFF\x10\x00\x00\x00WAVEfmt garbage that is not audio" * 20)
    assert corrupt.status_code == 400 and "refused" in corrupt.json()["message"]
    assert str(engine.uploads) not in corrupt.json()["message"]  # our temp path is not the user's business
    assert post(_wav(40.0, rate=8000)).status_code == 400  # longer than a command (load_audio's 30 s)
    assert post(_wav(1.0), "text/plain").status_code == 415
    assert post(b"").status_code == 400
    assert session.turns == 0 and list(engine.uploads.iterdir()) == []  # nothing kept of the refused ones
    assert post(_wav(1.0)).status_code == 400  # a steady tone: no speech in it
    with client.websocket_connect(_auth("/ws")) as ws:
        ws.receive_json()
        ok = post(SPOKEN.read_bytes())
        seen = _until(ws, "done")
    assert ok.status_code == 202
    assert seen[0]["type"] == "turn_start" and seen[0]["utterance"] == "(recording)"
    assert str(engine.uploads) not in str(seen)  # the page never sees our temp path
    assert float(ok.headers["X-Audio-Seconds"]) == pytest.approx(sf.info(str(SPOKEN)).duration, abs=0.01)
    _wait_idle(engine)
    (path,) = session.utterances
    assert isinstance(path, Path) and path.parent == engine.uploads and session.upload_existed == [True]
    assert not path.exists()  # deleted once its turn was done
    assert engine.snapshot()["history"][-1]["heard"] == "pick up the red apple"
    assert engine.snapshot()["history"][-1]["utterance"] == "(recording)"  # never the temp path
    uploads = engine.uploads
    engine.close()
    assert not uploads.exists()


# -- parts ---------------------------------------------------------------------------------------------

def test_answers_name_candidates_by_where_they_are_seen():
    asked = {"status": "asked", "question": "which red apple do you mean?", "candidates": CANDIDATES}
    assert [a["say"] for a in answers_for(asked)] == ["the left one", "the right one", "cancel"]
    behind = {**asked, "candidates": [{"position": [0.4, 0.0, 0.0]}, {"position": [0.7, 0.02, 0.0]}]}
    assert [a["say"] for a in answers_for(behind)] == ["the front one", "the back one", "cancel"]
    offer = {"status": "asked", "question": "do you mean the yellow banana?", "candidates": []}
    assert [a["say"] for a in answers_for(offer)] == ["yes", "no", "cancel"]
    confirm = {**asked, "question": "I will pick the apple on the left: unsure. Shall I? (yes / no)"}
    assert [a["say"] for a in answers_for(confirm)] == ["the left one", "the right one", "yes", "no, the other one",
                                                        "cancel"]
    zh = {**asked, "question": "我看到不止一个红色的苹果，你要哪一个？"}
    assert [a["say"] for a in answers_for(zh)] == ["左边的那个", "右边的那个", "取消"]
    assert [a["say"] for a in answers_for({**zh, "question": "我没看到蓝色的香蕉，但是有黄色的香蕉，你要的是它吗？",
                                           "candidates": []})] == ["是", "不", "取消"]
    assert answers_for({"status": "success"}) == []


def test_depth_colour_map_and_point_encoding():
    depth = np.array([[0.5, 1.0, 1.5, 0.0, np.nan]], dtype=np.float32)
    colours = encode.depth_colours(depth).astype(int)
    assert (colours[0, 3] == 0).all() and (colours[0, 4] == 0).all()  # no reading: black
    assert colours[0, 0].sum() > colours[0, 1].sum() > colours[0, 2].sum()  # near is bright
    pts = np.arange(3 * 100, dtype=float).reshape(100, 3)
    pts[5] = np.nan
    b64, n = encode.points_b64(pts, limit=10)
    back = np.frombuffer(__import__("base64").b64decode(b64), dtype="<f4").reshape(-1, 3)
    assert n == 10 == len(back) and np.isfinite(back).all() and back[0, 0] == 0 and back[-1, 0] == 297


# -- the command line -------------------------------------------------------------------------------

def test_a_port_in_use_is_named_and_nothing_loads(capsys, monkeypatch):
    import saygrasp.cli.serve as serve

    built = []
    monkeypatch.setattr(serve, "Session", lambda *a, **k: built.append(a))  # refused before any model loads
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen(1)
        port = taken.getsockname()[1]
        code = main(["serve", "--scene", str(DEMO), "--port", str(port)])
    err = capsys.readouterr().err
    assert code == 2 and f"port {port}" in err and "in use" in err and "Traceback" not in err
    assert built == []


def test_another_host_warns(capsys):
    with socket.socket() as taken:
        taken.bind(("0.0.0.0", 0))
        taken.listen(1)
        code = main(["serve", "--scene", str(DEMO), "--host", "0.0.0.0", "--port", str(taken.getsockname()[1])])
    err = capsys.readouterr().err
    assert code == 2 and "warning: serving on 0.0.0.0" in err


# -- the real session ------------------------------------------------------------------------------

@pytest.mark.slow
def test_the_real_session_streams_the_motion_and_stops_on_request():
    """The demo scene at real-time pace: the views stream while the arm moves, STOP halts it (the
    turn ends "stopped"), and the session takes the next command."""
    from saygrasp.app.session import Session

    engine = Engine(Session(DEMO, pace=1.0))
    try:
        engine.start(speech=False)
        client = TestClient(create_app(engine, TOKEN))
        with client.websocket_connect(_auth("/ws")) as ws:
            assert ws.receive_json()["view"]["rgb"].startswith("data:image/jpeg")
            assert client.post(_auth("/api/say"), json={"text": "pick up the blue can"}).status_code == 202
            seen = _until(ws, "stage", limit=200)
            while seen[-1].get("stage") != "execution":
                seen += _until(ws, "stage", limit=200)
            moving = _until(ws, "view", limit=200) + _until(ws, "view", limit=200)
            assert client.post(_auth("/api/say"), json={"text": "pick up the banana"}).status_code == 409
            assert client.post(_auth("/api/stop")).json() == {"stopped": True}
            done = _until(ws, "done", limit=400)[-1]["result"]
        assert done["status"] == "stopped" and done["holding"] is None
        assert len([m for m in moving if m["type"] == "view"]) == 2
        assert any(m["type"] == "perception" and m["grasp"] for m in seen)
        assert client.post(_auth("/api/say"), json={"text": "cancel"}).status_code == 202
        _wait_idle(engine, timeout=60)
        assert [h["status"] for h in engine.snapshot()["history"]] == ["stopped", "refused"]
    finally:
        engine.close()


def test_the_page_says_when_the_person_starts_speaking(served):
    """POST /api/listening (the talk button went down): the session starts looking, on the engine's
    thread; while a turn runs it does not (the table is not as it will be)."""
    client, engine, session = served
    assert client.post(_auth("/api/listening")).json() == {"looking": True}
    _wait_idle(engine)
    engine.submit("noop").result(timeout=10)  # the engine thread ran the look before this turn
    assert session.looks == 1 and len(session.threads) == 1
    session.hold = True
    engine.submit("pick up the can")
    assert client.post(_auth("/api/listening")).json() == {"looking": False}
    engine.stop()
    _wait_idle(engine)
    assert session.looks == 1
