"""The ``saygrasp`` command.

Each stage contributes its own sub-commands through a ``register(subparsers)``
function in its ``commands`` module; this file only wires them together and
turns every ``SaygraspError`` into one readable line and a non-zero exit.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import logging
import os
import sys
import tempfile
import traceback
from pathlib import Path

from saygrasp.core.errors import SaygraspError

# The exit-code contract every subcommand follows (docs/cli.md).
EXIT_DONE = 0  # done: the grasp / place / check / listing the command asked for
EXIT_REFUSED = 1  # refused, asked back, or failed safely (the arm did not do it)
EXIT_BAD_INPUT = 2  # bad input, usage or setup: nothing ran (argparse uses 2 for usage too)
EXIT_INTERNAL = 70  # a bug in saygrasp (sysexits' EX_SOFTWARE); the traceback goes to a file
EXIT_INTERRUPTED = 130  # Ctrl-C (128 + SIGINT); the run's record says what moved

# Order = order in `saygrasp --help`.
COMMAND_MODULES = (
    "saygrasp.cli.pipeline",  # demo, run, bench
    "saygrasp.cli.scene",  # scene check / render
    "saygrasp.cli.objects",  # objects list / show
    "saygrasp.cli.listen",  # listen
    "saygrasp.cli.parse",  # parse
    "saygrasp.cli.perceive",  # perceive
    "saygrasp.cli.capture",  # capture
)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="saygrasp",
        description="Say what to pick up; a robot arm finds it, estimates its pose and grasps it.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMAND_MODULES:
        if importlib.util.find_spec(name) is None:
            continue
        importlib.import_module(name).register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    # MuJoCo picks its GL backend at import time: choose (EGL, else OSMesa) before any stage imports it.
    from saygrasp.sim.gl import ensure_gl_backend

    ensure_gl_backend()
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # usage errors (2) and --help (0), as a code for callers of main()
        return exc.code if isinstance(exc.code, int) else EXIT_BAD_INPUT
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO,
        format="%(levelname)s %(name)s: %(message)s",
    )
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return int(args.func(args) or 0)
    except SaygraspError as err:
        fix = f" Fix: {err.fix}" if err.fix else ""
        print(f"error: {err.problem.rstrip('.')}.{fix}", file=sys.stderr)
        _print_notes(err)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt as err:
        print("interrupted", file=sys.stderr)
        _print_notes(err)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # `saygrasp ... | head`: the reader left; not an error of ours
        sys.stderr.close()
        return EXIT_DONE
    except OSError as err:  # a path the system refuses (too long, no permission, disk full): the input to fix
        name = f": {str(err.filename)[:200]}" if err.filename else ""
        print(f"error: {err.strerror or err}{name}. Fix: check the path and the space and permissions there.",
              file=sys.stderr)
        _print_notes(err)
        return EXIT_BAD_INPUT
    except Exception as err:  # a bug of ours: one line for the user, the traceback kept in a file
        where = _save_traceback()
        print(f"internal error: {type(err).__name__}: {err}. This is a bug in saygrasp, not in your input; "
              f"the traceback is in {where}.", file=sys.stderr)
        _print_notes(err)
        if args.verbose:
            traceback.print_exc()
        return EXIT_INTERNAL


def _print_notes(err: BaseException) -> None:
    for note in getattr(err, "__notes__", ()):
        print(f"note: {note}", file=sys.stderr)


def _save_traceback() -> Path:
    folder = Path(tempfile.gettempdir()) / "saygrasp-records"
    folder.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(prefix="traceback-", suffix=".txt", dir=folder)
    with os.fdopen(fd, "w") as f:
        f.write(traceback.format_exc())
    return Path(name)


if __name__ == "__main__":
    raise SystemExit(main())
