"""The one thread that drives the session, and the fan-out of what it does to every open page.

MuJoCo's rendering and the session's state are not thread-safe, so every call on the session (the
model load, each turn, each render) runs on one worker thread this module owns; ``stop()`` is the only
call made from another thread (the session's stop is thread-safe: it halts the arm where it is).

One motion at a time: ``submit`` refuses (``Busy``) an utterance that arrives while a turn runs,
with a message saying so; nothing is queued, so a command the user has since changed their mind
about never runs later, and two turns never interleave. Each event of a turn is encoded once
(``web.encode``) and handed to every subscriber's asyncio queue on that subscriber's own loop, so
a second tab watches the same turn. The engine keeps the current state (the last view and
perception, the turn in progress, the history), so a page that connects, or reconnects after its
connection dropped mid-motion, is sent it first: the motion itself never depends on a connection.
"""

from __future__ import annotations

import asyncio
import logging
import shutil
import tempfile
import threading
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from saygrasp.web.answers import answers_for
from saygrasp.web.encode import perception_message, view_message

log = logging.getLogger(__name__)

HISTORY_LIMIT = 200  # turns kept for a page that connects later
VIEW_BACKLOG = 4  # a subscriber this many messages behind skips views (each one supersedes the last)


class Busy(Exception):
    """A turn is running; the new utterance was not taken."""


@dataclass(eq=False)
class Subscriber:
    """One open page: its event loop and the queue its websocket handler reads."""

    loop: asyncio.AbstractEventLoop
    queue: asyncio.Queue = field(default_factory=asyncio.Queue)


class Engine:
    """``Engine(session)``: ``start()`` loads the models, ``submit(utterance)`` runs a turn in the
    background, ``stop()`` halts the arm, ``subscribe()`` gives a page the state and then the events."""

    def __init__(self, session) -> None:
        self.session = session
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="saygrasp-engine")
        self._lock = threading.Lock()
        self._subscribers: set[Subscriber] = set()
        self._busy = False
        self._turn: dict | None = None  # the turn in progress: number, utterance, stage, heard, command
        self._view: dict | None = None
        self._perception: dict | None = None
        self._history: list[dict] = []
        self.uploads = Path(tempfile.mkdtemp(prefix="saygrasp-serve-"))  # ours: removed by close()

    # -- the engine thread -------------------------------------------------------------------

    def start(self, speech: bool = True) -> float:
        """Load the models and render the first view (blocking); seconds the load took."""
        return self._pool.submit(self._start, speech).result()

    def _start(self, speech: bool) -> float:
        seconds = float(self.session.preload(speech=speech) or 0.0)
        self._refresh_view()
        return seconds

    def submit(self, utterance: str | Path) -> Future:
        """Run one turn on the engine thread. ``Busy`` when one is already running."""
        with self._lock:
            if self._busy:
                n = self._turn.get("turn") if self._turn else None
                raise Busy(f"the robot is busy with turn {n}; wait until it is done, or press stop"
                           if n else "the robot is busy; wait until it is done, or press stop")
            # Resume when the utterance is taken, not when its turn begins on the engine thread: a stop
            # pressed in between (just after "say") then holds for this turn.
            self.session.resume()
            self._busy = True
            self._turn = {"utterance": str(utterance) if isinstance(utterance, str) else "(recording)",
                          "stage": None, "heard": None, "command": None}
        return self._pool.submit(self._run, utterance)

    def listening(self) -> bool:
        """The person began to speak (the page's talk button is down): the session takes the frame and
        begins perceiving, so the scene is ready when the recording arrives. False when a turn runs
        (the table is not as it will be)."""
        with self._lock:
            if self._busy:
                return False
            self._pool.submit(self.session.listening)
        return True

    def _run(self, utterance: str | Path) -> dict | None:
        entry = None
        try:
            result = self.session.turn(utterance, on_event=self._on_event, resume=False)
            entry = {**result.to_dict(), "utterance": self._turn.get("utterance") if self._turn else None}
            entry["answers"] = answers_for(entry)
        except Exception as err:  # a bug in a turn must not take the server down; the arm is halted
            log.exception("the turn failed")
            self.session.stop()
            entry = {"turn": (self._turn or {}).get("turn"), "status": "failed", "heard": "",
                     "reason": f"internal error: {type(err).__name__}: {err}", "answers": []}
        finally:
            if isinstance(utterance, Path) and utterance.parent == self.uploads:
                utterance.unlink(missing_ok=True)
            try:
                self._refresh_view()  # the table after the turn, whatever the turn sent
            except Exception:
                log.exception("rendering the view after the turn failed")
            with self._lock:
                if entry is not None:
                    self._history = (self._history + [entry])[-HISTORY_LIMIT:]
                self._busy = False
                self._turn = None
                self._publish_locked({"type": "done", "result": entry, "busy": False})
        return entry

    def _on_event(self, kind: str, data: dict) -> None:
        """The session's callback (engine thread): encode, remember, fan out."""
        if kind == "view":
            msg = view_message(data)
        elif kind == "perception":
            msg = perception_message(data)
        elif kind == "done":
            return  # sent by _run once the turn has returned, with the history entry
        else:
            msg = {"type": kind, **{k: v for k, v in data.items() if _plain(v)}}
        with self._lock:
            if kind == "turn_start" and self._turn is not None:
                msg["utterance"] = self._turn["utterance"]  # a recording is "(recording)", not our temp path
            if kind == "view":
                self._view = msg
            elif kind == "perception":
                self._perception = msg
            elif self._turn is not None and kind in ("turn_start", "stage", "heard", "command"):
                key = {"turn_start": "turn", "stage": "stage", "heard": "heard", "command": "command"}[kind]
                self._turn[key] = data.get("text" if kind == "heard" else key)
                if kind == "turn_start":
                    self._perception = None  # the last turn's box and grasp no longer hold
            self._publish_locked(msg)

    def _refresh_view(self) -> None:
        msg = view_message(self.session.render_view())
        with self._lock:
            self._view = msg
            self._publish_locked(msg)

    # -- any thread ----------------------------------------------------------------------------

    @property
    def busy(self) -> bool:
        return self._busy

    def stop(self) -> bool:
        """Halt the arm now (thread-safe). True when a turn was taken and has not ended; the stop holds
        for the rest of that turn, even one that has not begun on the engine thread yet."""
        with self._lock:
            busy = self._busy
            if busy:
                self.session.stop()
                self._publish_locked({"type": "stopping"})
        return busy

    def snapshot(self) -> dict:
        with self._lock:
            return self._snapshot_locked()

    def _snapshot_locked(self) -> dict:
        return {"type": "state", "busy": self._busy, "turn": dict(self._turn) if self._turn else None,
                "view": self._view, "perception": self._perception, "history": list(self._history)}

    def subscribe(self, loop: asyncio.AbstractEventLoop) -> tuple[Subscriber, dict]:
        """A new subscriber and the state as of its subscription (no event is lost or sent twice)."""
        sub = Subscriber(loop)
        with self._lock:
            self._subscribers.add(sub)
            return sub, self._snapshot_locked()

    def unsubscribe(self, sub: Subscriber) -> None:
        with self._lock:
            self._subscribers.discard(sub)

    def _publish_locked(self, msg: dict) -> None:
        for sub in list(self._subscribers):
            if msg["type"] == "view" and sub.queue.qsize() >= VIEW_BACKLOG:
                continue  # a slow page skips a frame rather than fall further behind
            try:
                sub.loop.call_soon_threadsafe(sub.queue.put_nowait, msg)
            except RuntimeError:  # its loop has closed: the page is gone
                self._subscribers.discard(sub)

    def close(self) -> None:
        """Halt any motion, close the session on its thread, remove the upload folder."""
        self.stop()
        try:
            self._pool.submit(self.session.close).result(timeout=30)
        except Exception:
            log.exception("closing the session failed")
        self._pool.shutdown(wait=False, cancel_futures=True)
        shutil.rmtree(self.uploads, ignore_errors=True)


def _plain(value) -> bool:
    """JSON-ready as it is (the session's dicts of command and numbers; no arrays)."""
    return value is None or isinstance(value, (str, int, float, bool, list, dict))
