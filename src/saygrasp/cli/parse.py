"""``saygrasp parse "TEXT"``: print the parsed Command as JSON.

Exit codes (the project's contract): 0 parsed and ok; 1 parsed but ambiguous or
rejected (the question or the reason on stderr); 2 bad input (empty or
whitespace-only text, a library folder that cannot be read).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.language.parse import declared_language_mismatch, parse
from saygrasp.objects.library import ObjectLibrary

EXIT_NOT_OK = 1
EXIT_BAD_INPUT = 2


def _library(folders: list[Path]) -> ObjectLibrary:
    return ObjectLibrary.from_folders(*folders) if folders else ObjectLibrary.builtin()


def run_parse(args: argparse.Namespace) -> int:
    text = args.text if isinstance(args.text, str) else ""
    if not text.strip() or "\x00" in text:
        print('error: the command text is empty (or holds a NUL byte); give it in quotes, e.g. '
              'saygrasp parse "pick up the red apple"', file=sys.stderr)
        return EXIT_BAD_INPUT
    mismatch = declared_language_mismatch(text, args.language)
    if mismatch:
        print(f"rejected: {mismatch}", file=sys.stderr)
        return EXIT_NOT_OK
    command = parse(text, _library(args.library), language=args.language)
    print(json.dumps(command.to_dict(), ensure_ascii=False, indent=2))
    if command.status != "ok":
        print(f"{command.status}: {command.message}", file=sys.stderr)
        return EXIT_NOT_OK
    return 0


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("parse", help=help_of("parse"))
    p.add_argument("text", help='the command, e.g. "pick up the red apple"')
    cli_types.add_library_option(p)
    p.add_argument("--language", choices=("en", "zh"), help="skip language detection")
    p.set_defaults(func=run_parse)
