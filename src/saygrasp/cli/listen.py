"""``saygrasp listen FILE``: transcribe a spoken command and show what it means.

Exit codes (the CLI's contract, docs/cli.md): 0 a command was heard and parses; 1 heard but not
acted on (doubted or unclear transcript, another language, a rejected or ambiguous command: the
reason is printed); 2 bad input (an ``AudioError``: missing, corrupt, silent, ... audio; usage)."""

from __future__ import annotations

import argparse
import json
import logging
import sys

from saygrasp.cli.commands import help_of
from saygrasp.core.errors import SaygraspError
from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.speech import audio as speech_audio
from saygrasp.app.plausibility import review
from saygrasp.speech.recognizer import Recognizer
from saygrasp.speech.vocabulary import vocabulary_prompts

log = logging.getLogger(__name__)
EXIT_DONE, EXIT_REFUSED = 0, 1  # saygrasp.cli's contract; 2 comes from a SaygraspError there


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "listen",
        help=help_of("listen"),
        description="Transcribe a spoken command offline with Whisper and print the transcript "
        "and, when the language stage is installed, the parsed Command, as JSON.",
    )
    p.add_argument("file", nargs="?", help="recording of the command (WAV, FLAC or OGG, any rate)")
    p.add_argument("--model", help="Whisper model folder or name (default: the packaged base model)")
    p.add_argument("--language", choices=("en", "zh"), help="the speaker's language (detection still runs: speech that is clearly another language is refused, exit 1)")
    p.add_argument("--mic", type=float, metavar="SECONDS", help="record from the microphone instead of a file")
    p.add_argument("--no-parse", action="store_true", help="print only the transcript")
    p.set_defaults(func=_cmd_listen)


def _cmd_listen(args: argparse.Namespace) -> int:
    if (args.file is None) == (args.mic is None):
        raise SaygraspError("give either a recording FILE or --mic SECONDS", "e.g. saygrasp listen command.wav")
    if not getattr(args, "verbose", False):
        # Keep the output to the JSON (or one error line): model-loading chatter only with -v.
        for name in ("faster_whisper", "saygrasp.speech"):
            logging.getLogger(name).setLevel(logging.WARNING)
    # The audio is loaded and checked before any model: a bad file is refused in a fraction of a second.
    audio = speech_audio.record(args.mic) if args.mic is not None else speech_audio.load_audio(args.file)
    for warning in audio.warnings:
        print(f"warning: {warning}", file=sys.stderr)
    library = ObjectLibrary.builtin()
    transcript = Recognizer(model=args.model, read_command=parse).transcribe(
        audio, prompt=vocabulary_prompts(library), language=args.language
    )
    out: dict[str, object] = {"transcript": transcript.to_dict()}
    if not transcript.ok:
        # Heard, but not believed (another language, a doubted reading, no words): say why, exit 1.
        print(json.dumps(out, ensure_ascii=False, indent=2))
        print(f"not understood ({transcript.status}): {transcript.message}", file=sys.stderr)
        return EXIT_REFUSED
    if args.no_parse:
        print(json.dumps(out, ensure_ascii=False, indent=2))
        return EXIT_DONE
    # As the pipeline does: a command made of the recogniser's guesses is a question.
    command = review(parse(transcript.text, library, language=transcript.language), transcript, library)
    out["command"] = command.to_dict()
    print(json.dumps(out, ensure_ascii=False, indent=2))
    if command.status != "ok":  # rejected or asked back: nothing to act on
        print(f"not a command to act on ({command.status}): {command.message}", file=sys.stderr)
        return EXIT_REFUSED
    return EXIT_DONE
