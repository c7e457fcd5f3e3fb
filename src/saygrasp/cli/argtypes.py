"""Argument types shared by every subcommand, so one kind of value is checked one way everywhere.

argparse turns the ``ArgumentTypeError`` these raise into a usage error (exit 2)
that names the flag, before anything loads or moves.
"""

from __future__ import annotations

import argparse
import unicodedata
from pathlib import Path

from saygrasp.core.limits import MAX_SEED


def _int(text: str) -> int:
    try:
        return int(text, 10)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None


def positive_int(text: str) -> int:
    """A count: 1 or more (rounds, episodes, workers)."""
    value = _int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is not 1 or more")
    return value


def bounded_int(low: int, high: int):
    def parse(text: str) -> int:
        value = _int(text)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"{value} is not between {low} and {high}")
        return value

    parse.__name__ = f"integer {low}..{high}"
    return parse


def seed(text: str) -> int:
    """A random seed numpy accepts: 0 to 2**32 - 1."""
    value = _int(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"{value} is not between 0 and {MAX_SEED}")
    return value


def text_argument(text: str) -> str:
    """Command text from the command line: not blank, no control or invisible format characters
    (a right-to-left override or a zero-width space makes what is shown differ from what is read)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("the command is empty")
    hidden = sorted({f"U+{ord(c):04X}" for c in text
                     if unicodedata.category(c) in ("Cc", "Cf") and c not in "\t\n\r"})
    if hidden:
        raise argparse.ArgumentTypeError(f"the command holds control or invisible characters ({', '.join(hidden[:4])})")
    return text


def existing_file(text: str) -> Path:
    return _existing(text, Path.is_file, "a file")


def scene_file(text: str) -> Path:
    """A scene file, or the name of a built-in scene (``tabletop_no_model``), as ``saygrasp run`` takes."""
    from saygrasp.sim.scene_file import resolve_scene_path  # argparse types load before any command runs

    return existing_file(str(resolve_scene_path(text)))


def existing_folder(text: str) -> Path:
    return _existing(text, Path.is_dir, "a folder")


def _existing(text: str, is_kind, kind: str) -> Path:
    path = Path(text)
    try:
        if not path.exists():
            raise argparse.ArgumentTypeError(f"{text[:200]} does not exist")
        if not is_kind(path):
            raise argparse.ArgumentTypeError(f"{text[:200]} is not {kind}")
    except OSError as err:  # a name too long, a symlink loop: the path itself is the problem
        raise argparse.ArgumentTypeError(f"{text[:200]}: {err.strerror or err}") from None
    return path


def add_library_option(parser: argparse.ArgumentParser) -> None:
    """``--library DIR`` (repeatable): the same name and meaning on every subcommand."""
    parser.add_argument("--library", type=existing_folder, action="append", default=[], metavar="DIR",
                        help="extra object folder(s), added to the built-in objects (docs/object_format.md)")
