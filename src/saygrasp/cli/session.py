"""``saygrasp session``: talk to the simulated arm, one line of stdin per turn.

A line is a typed command or answer, or ``@path.wav`` (a recording of one). Human-readable lines go to
stderr; with ``--json`` one JSON object per turn goes to stdout (docs/cli.md, "saygrasp session").
"quit" or the end of input ends the session (exit 0); Ctrl-C halts the arm and ends it (exit 130).
A line that is not text (binary bytes, control characters, over ``MAX_LINE_CHARS``) or names a missing
recording is refused with a message, and the session goes on.
"""

from __future__ import annotations

import argparse
import json
import queue
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor, wait
from pathlib import Path
from typing import BinaryIO, TextIO

from saygrasp.app.followup import said_name
from saygrasp.app.dialogue import normalise
from saygrasp.app.config import PipelineConfig
from saygrasp.app.session import Session, TurnResult
from saygrasp.app.utterance import MAX_UTTERANCE_CHARS, text_refusal
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.errors import AudioError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.speech.audio import Audio
from saygrasp.speech.microphone import Microphone
from saygrasp.speech.tts import Voice

MAX_LINE_CHARS = MAX_UTTERANCE_CHARS
QUIT_WORDS = frozenset({"quit", "exit", "bye", "退出"})
STOP_WORDS = frozenset({"stop", "halt", "freeze", "停", "停止", "停下", "别动"})
EXIT_INTERRUPTED = 130


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("session", help=help_of("session"),
                              description="Reads one command (or answer) per line on stdin: typed text, or "
                                          "@path.wav for a recording. 'quit' or end of input ends it.")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--scene", type=cli_types.scene_file,
                       help="scene YAML or a built-in scene name, simulated (see docs/scene_format.md)")
    where.add_argument("--frame", type=cli_types.existing_folder, metavar="DIR",
                       help="a real camera's frame folder (docs/frame_format.md), read again every turn; a dry "
                            "run (plans, moves nothing) unless --host")
    p.add_argument("--host", help="with --frame: the real arm's address (the --robot's driver must be installed)")
    p.add_argument("--robot", choices=("panda", "ur5e"), help="override the scene's (or the frame's) robot")
    p.add_argument("--camera", help="camera name (default: the scene's first camera)")
    cli_types.add_library_option(p)
    p.add_argument("--json", action="store_true", help="one JSON object per turn on stdout (docs/cli.md)")
    p.add_argument("--mic", action="store_true", help="speak commands: an empty line (Enter) starts push-to-talk, "
                   "the next Enter or a pause ends it (needs sounddevice and a microphone)")
    p.add_argument("--mic-device", help="input device name or index for --mic (default: the system's)")
    p.add_argument("--speech-window", type=float, metavar="SECONDS",
                   help="Whisper's encoder window (default: its 30 s); 8 recognises ~2.6x faster on 2 cores "
                        "but hears 2-3 points fewer commands right (docs/session_speed.md)")
    p.add_argument("--no-moving-others", dest="move_others", action="store_false",
                   help="never move an object the command did not name: refuse when others are in the way "
                        "(default: set them aside or push them first, saying so; docs/clear_the_way.md)")
    p.add_argument("--speak", action="store_true", help="say questions and outcomes aloud (espeak-ng; Piper "
                   "where installed and SAYGRASP_PIPER_MODEL names its voice)")
    p.set_defaults(func=_cmd_session)


def check_line(raw: bytes) -> tuple[str | None, str]:
    """The text of one stdin line, or None and why it is refused."""
    raw = raw.rstrip(b"\r\n")
    if len(raw) > 4 * MAX_LINE_CHARS:
        return None, f"the line is over {4 * MAX_LINE_CHARS} bytes long; a command is one sentence (at most {MAX_LINE_CHARS} characters)"
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        return None, "the line is not UTF-8 text (binary bytes?); type a command, e.g. 'pick up the red apple'"
    why = text_refusal(text)
    return (None, why) if why else (text.strip(), "")


def _cmd_session(args: argparse.Namespace) -> int:
    library = ObjectLibrary.from_folders(*args.library) if args.library else ObjectLibrary.builtin()
    microphone = None
    if args.mic:
        try:
            microphone = Microphone(device=args.mic_device).open()
        except AudioError as err:  # no package, no device: say so, and typing still works
            _say(f"no microphone: {err}; type commands instead")
    voice = Voice() if args.speak else None
    # MuJoCo's GL context lives in the thread that made it: the world is built, stepped, rendered and
    # closed in one engine thread; the main thread only reads input and may call stop().
    with ThreadPoolExecutor(max_workers=1, thread_name_prefix="saygrasp-engine") as engine:
        session = engine.submit(Session, args.scene, library, robot=args.robot, camera=args.camera,
                                frame=args.frame, host=args.host,
                                config=PipelineConfig(move_others=args.move_others,
                                                      speech_window_s=args.speech_window)).result()
        try:
            setup = engine.submit(session.preload, speech=microphone is not None).result()
            hint = "Enter to talk, " if microphone is not None else ""
            _say(f"session ready ({setup:.1f} s); {hint}type a command, @file.wav for a recording, 'stop' halts "
                 "the arm, 'quit' ends")
            return run_loop(session, sys.stdin.buffer, sys.stdout if args.json else None, engine=engine,
                            microphone=microphone, voice=voice)
        finally:
            engine.submit(session.close).result()
            if voice is not None:
                voice.close()


def run_loop(session, stdin: BinaryIO, json_out: TextIO | None, engine: ThreadPoolExecutor | None = None,
             microphone: Microphone | None = None, voice: Voice | None = None) -> int:
    """Read lines until "quit" or the end of input; one turn per line, run in ``engine`` while this
    thread keeps reading: "stop" (or Ctrl-C) during a turn halts the arm at once and the session goes
    on; other lines typed meanwhile wait their turn. Ctrl-C with nothing running ends the session (130).
    With ``microphone``, an empty line starts push-to-talk (the next Enter, or silence, ends it)."""
    own_engine = engine is None
    engine = engine or ThreadPoolExecutor(max_workers=1, thread_name_prefix="saygrasp-engine")
    lines: queue.Queue[bytes | None] = queue.Queue()
    busy = threading.Event()
    talking = threading.Event()  # set while push-to-talk records; the next Enter clears it
    threading.Thread(target=_read_lines, args=(stdin, lines, busy, talking, session), daemon=True).start()
    try:
        while True:
            raw = _next_line(lines)
            if raw is None:
                return 0
            text, why = check_line(raw)
            utterance: str | Path | Audio | None = None
            if text is not None and not text:
                if microphone is None:
                    continue  # a blank line: nothing said
                utterance = _push_to_talk(microphone, talking, session, json_out, engine)
                if utterance is None:
                    continue
            elif text is not None and text.lower() in QUIT_WORDS:
                return 0
            elif text is not None and is_stop(text):
                session.stop()  # harmless when idle: the next turn resumes
                _refuse(session, text, "nothing is moving; the arm holds where it is", json_out)
                continue
            elif text is None:
                _refuse(session, "", why, json_out)
                continue
            if utterance is None:
                assert text is not None
                utterance = text
                if text.startswith("@"):
                    path = Path(text[1:].strip()).expanduser()
                    if not path.is_file():
                        _refuse(session, text, f"no recording at {str(path)[:200]}; give an existing WAV/FLAC/OGG "
                                               "file after @", json_out)
                        continue
                    utterance = path
            result = _run_turn(engine, session, utterance, busy)
            _show(result, json_out, voice)
    except KeyboardInterrupt:
        session.stop()  # the arm holds where it is
        _say("interrupted: the arm is stopped")
        return EXIT_INTERRUPTED
    finally:
        if own_engine:
            engine.shutdown(wait=False)


def _say_event(kind: str, data: dict) -> None:
    """What the robot says while a turn runs ("the can is in the way; I will move it to the right first")."""
    if kind == "say":
        _say(f"robot: {data.get('text', '')}")


def _run_turn(engine: ThreadPoolExecutor, session, utterance, busy: threading.Event):
    """One turn in the engine thread; Ctrl-C meanwhile stops the arm, and the turn ends "stopped"."""
    session.resume()  # here, not on the engine thread: a "stop" read from now on holds for this turn
    busy.set()
    try:
        future = engine.submit(session.turn, utterance, on_event=_say_event, resume=False)
        while not future.done():
            try:
                wait([future], timeout=0.2)
            except KeyboardInterrupt:  # a signal reaches only this thread: the turn goes on, halted
                session.stop()
                _say("Ctrl-C: stopping the arm (Ctrl-C again when nothing moves ends the session)")
        return future.result()
    finally:
        busy.clear()


def _next_line(lines: queue.Queue[bytes | None]) -> bytes | None:
    while True:  # a timeout, so that Ctrl-C reaches this thread while it waits
        try:
            return lines.get(timeout=0.2)
        except queue.Empty:
            continue


def _read_lines(stdin: BinaryIO, lines: queue.Queue[bytes | None], busy: threading.Event,
                talking: threading.Event, session) -> None:
    """stdin's lines into ``lines``; "stop" while a turn runs, and Enter while push-to-talk records,
    act at once instead of waiting in the queue."""
    try:
        for raw in _lines(stdin):
            text, _ = check_line(raw)
            if talking.is_set() and text == "":
                talking.clear()
                continue
            if busy.is_set() and text is not None and is_stop(text):
                session.stop()
                _say("stopping the arm")
                continue
            lines.put(raw)
    finally:
        lines.put(None)


def _push_to_talk(microphone: Microphone, talking: threading.Event, session, json_out: TextIO | None,
                  engine: ThreadPoolExecutor) -> Audio | None:
    """One utterance from the microphone; once the voice begins, the engine thread (idle while we
    record) starts looking at the table, so the scene is ready when the words are, and at each pause
    it starts recognising what was said so far (taken if the speaker says no more)."""
    _say("listening... (Enter to finish)")
    talking.set()
    try:
        return microphone.record(until=_cleared(talking), on_voice=lambda: engine.submit(session.listening),
                                 on_pause=lambda samples: engine.submit(session.paused, samples))
    except AudioError as err:
        _refuse(session, "", str(err), json_out)
        return None
    finally:
        talking.clear()


def _cleared(flag: threading.Event) -> threading.Event:
    """An event that is set once ``flag`` is cleared (the microphone waits for "set")."""
    done = threading.Event()

    def watch() -> None:
        while flag.is_set():
            time.sleep(0.05)
        done.set()

    threading.Thread(target=watch, daemon=True).start()
    return done


def is_stop(text: str) -> bool:
    return normalise(text) in STOP_WORDS


def _lines(stdin: BinaryIO) -> Iterator[bytes]:
    """stdin's lines; one longer than a command can be is read in pieces and given as its first piece
    plus a marker byte, so that a megabyte without a newline never sits in memory whole."""
    limit = 4 * MAX_LINE_CHARS + 1
    while True:
        raw = stdin.readline(limit)
        if not raw:
            return
        if len(raw) == limit and not raw.endswith(b"\n"):
            while True:  # skip the rest of the line
                rest = stdin.readline(limit)
                if not rest or rest.endswith(b"\n"):
                    break
        yield raw


def _refuse(session, heard: str, why: str, json_out: TextIO | None) -> None:
    session.turns += 1
    held = getattr(session, "held", None)
    _show(TurnResult(turn=session.turns, heard=heard, status="refused", reason=why,
                     holding=held.object_name if held is not None else None), json_out)


def _show(result, json_out: TextIO | None, voice: Voice | None = None) -> None:
    line = f"[{result.turn}] {result.status}"
    if result.heard:
        line += f" \u2014 heard \u201c{result.heard[:120]}\u201d"
    if result.question:
        line += f"\n    question: {result.question}"
    elif result.reason:
        line += f": {result.reason}"
    if result.holding:
        line += f"\n    holding the {said_name(result.holding)}"
    _say(line)
    if voice is not None:
        problem = voice.check()
        if problem:
            _say(f"(--speak: {problem}; the session goes on in text)")
            voice.problem = problem + " "  # said once
        voice.say(result.question or _outcome_sentence(result))
    if json_out is not None:
        json_out.write(json.dumps(result.to_dict(), ensure_ascii=False) + "\n")
        json_out.flush()


def _outcome_sentence(result) -> str:
    name = said_name(result.holding) if result.holding else ""
    if result.status == "success":
        return f"done; I am holding the {name}" if name else "done"
    return {"stopped": "stopped", "refused": result.reason, "failed": f"that did not work: {result.reason}"}.get(
        result.status, "")


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)
