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
import sys
import unicodedata
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO, TextIO

from saygrasp.app.session import Session, TurnResult
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.objects.library import ObjectLibrary

MAX_LINE_CHARS = 500  # a spoken command is a sentence; a longer line is not one
QUIT_WORDS = frozenset({"quit", "exit", "bye", "退出"})
EXIT_INTERRUPTED = 130


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("session", help=help_of("session"),
                              description="Reads one command (or answer) per line on stdin: typed text, or "
                                          "@path.wav for a recording. 'quit' or end of input ends it.")
    p.add_argument("--scene", type=cli_types.existing_file, required=True,
                   help="scene YAML, simulated (see docs/scene_format.md)")
    p.add_argument("--robot", choices=("panda", "ur5e"), help="override the scene's robot")
    p.add_argument("--camera", help="camera name (default: the scene's first camera)")
    cli_types.add_library_option(p)
    p.add_argument("--json", action="store_true", help="one JSON object per turn on stdout (docs/cli.md)")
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
    if len(text) > MAX_LINE_CHARS:
        return None, f"the line has {len(text)} characters; a command is one sentence (at most {MAX_LINE_CHARS})"
    if any(unicodedata.category(ch) in ("Cc", "Cf", "Co", "Cs") and ch != "\t" for ch in text):
        return None, "the line holds control characters; type a command, e.g. 'pick up the red apple'"
    return text.strip(), ""


def _cmd_session(args: argparse.Namespace) -> int:
    library = ObjectLibrary.from_folders(*args.library) if args.library else ObjectLibrary.builtin()
    session = Session(args.scene, library, robot=args.robot, camera=args.camera)
    try:
        setup = session.preload(speech=False)
        _say(f"session ready ({setup:.1f} s); type a command, @file.wav for a recording, 'quit' to end")
        return run_loop(session, sys.stdin.buffer, sys.stdout if args.json else None)
    finally:
        session.close()


def run_loop(session, stdin: BinaryIO, json_out: TextIO | None) -> int:
    """Read lines until "quit" or the end of input; one turn per line. Returns the exit code."""
    try:
        for raw in _lines(stdin):
            text, why = check_line(raw)
            if text is not None and not text:
                continue  # a blank line: nothing said
            if text is not None and text.lower() in QUIT_WORDS:
                break
            if text is None:
                _refuse(session, "", why, json_out)
                continue
            utterance: str | Path = text
            if text.startswith("@"):
                path = Path(text[1:].strip()).expanduser()
                if not path.is_file():
                    _refuse(session, text, f"no recording at {str(path)[:200]}; give an existing WAV/FLAC/OGG "
                                           "file after @", json_out)
                    continue
                utterance = path
            result = session.turn(utterance)
            _show(result, json_out)
    except KeyboardInterrupt:
        session.stop()  # the arm holds where it is
        _say("interrupted: the arm is stopped")
        return EXIT_INTERRUPTED
    return 0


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


def _show(result, json_out: TextIO | None) -> None:
    line = f"[{result.turn}] {result.status}"
    if result.heard:
        line += f" \u2014 heard \u201c{result.heard[:120]}\u201d"
    if result.question:
        line += f"\n    question: {result.question}"
    elif result.reason:
        line += f": {result.reason}"
    if result.holding:
        line += f"\n    holding the {result.holding.replace('_', ' ')}"
    _say(line)
    if json_out is not None:
        json_out.write(json.dumps(result.to_dict(), ensure_ascii=False) + "\n")
        json_out.flush()


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)
