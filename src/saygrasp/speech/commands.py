"""``saygrasp listen FILE``: transcribe a spoken command and show what it means."""

from __future__ import annotations

import argparse
import json
import logging
import sys
from typing import Any

from saygrasp.errors import SaygraspError

log = logging.getLogger(__name__)


def register(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "listen",
        help="transcribe a spoken command (WAV/FLAC/OGG) and print it with its parsed Command as JSON",
        description="Transcribe a spoken command offline with Whisper and print the transcript "
        "and, when the language stage is installed, the parsed Command, as JSON.",
    )
    p.add_argument("file", nargs="?", help="recording of the command (WAV, FLAC or OGG, any rate)")
    p.add_argument("--model", help="Whisper model folder or name (default: the packaged base model)")
    p.add_argument("--language", choices=("en", "zh"), help="skip language detection")
    p.add_argument("--mic", type=float, metavar="SECONDS", help="record from the microphone instead of a file")
    p.add_argument("--no-parse", action="store_true", help="print only the transcript")
    p.set_defaults(func=_cmd_listen)


def _library() -> Any:
    from saygrasp.objects.library import ObjectLibrary

    return ObjectLibrary.builtin()


def _cmd_listen(args: argparse.Namespace) -> int:
    from saygrasp.speech.audio import load_audio, record
    from saygrasp.speech.recognizer import Recognizer
    from saygrasp.speech.vocabulary import vocabulary_prompts

    if (args.file is None) == (args.mic is None):
        raise SaygraspError("give either a recording FILE or --mic SECONDS", "e.g. saygrasp listen command.wav")
    if not getattr(args, "verbose", False):
        # Keep the output to the JSON (or one error line): model-loading chatter only with -v.
        for name in ("faster_whisper", "saygrasp.speech"):
            logging.getLogger(name).setLevel(logging.WARNING)
    audio = record(args.mic) if args.mic is not None else load_audio(args.file)
    for warning in audio.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    library = _library()
    transcript = Recognizer(model=args.model).transcribe(
        audio, prompt=vocabulary_prompts(library), language=args.language
    )
    if transcript.status == "unsupported_language":
        raise SaygraspError(
            f"the command is not English or Mandarin (it sounds like '{transcript.language}')",
            "say it in English or Mandarin, or pass --language en|zh",
        )
    if transcript.status == "unclear":
        raise SaygraspError("the recording is unclear: Whisper heard only a repetition loop", "say the command again, clearly")
    if transcript.status == "no_speech":
        raise SaygraspError("no words were recognised in the recording", "speak the command again, clearly")
    out: dict[str, Any] = {"transcript": transcript.to_dict()}
    if not args.no_parse:
        from saygrasp.language import parse
        from saygrasp.speech.plausibility import review

        # As the pipeline does: a command made of the recogniser's guesses is a question.
        command = parse(transcript.text, library, language=transcript.language)
        out["command"] = review(command, transcript, library).to_dict()
    print(json.dumps(out, ensure_ascii=False, indent=2))
    return 0
