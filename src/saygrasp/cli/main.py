"""The ``saygrasp`` command.

Each module of ``cli/`` adds its subcommands through a ``register(subparsers)``
function; this file only wires them together and turns every ``SaygraspError``
into one readable line and a non-zero exit.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
import tempfile
import traceback
from pathlib import Path

from saygrasp.cli.commands import COMMANDS
from saygrasp.core.errors import SaygraspError
from saygrasp.sim.gl import ensure_gl_backend

# The exit-code contract every subcommand follows (docs/cli.md).
EXIT_DONE = 0  # done: the grasp / place / check / listing the command asked for
EXIT_REFUSED = 1  # refused, asked back, or failed safely (the arm did not do it)
EXIT_BAD_INPUT = 2  # bad input, usage or setup: nothing ran (argparse uses 2 for usage too)
EXIT_INTERNAL = 70  # a bug in saygrasp (sysexits' EX_SOFTWARE); the traceback goes to a file
EXIT_INTERRUPTED = 130  # Ctrl-C (128 + SIGINT); the run's record says what moved


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The parser of ``command`` (its module registers it), or, with none, of every subcommand by
    name and one-line help only (for ``--help`` and usage errors).

    Each subcommand's module imports the stages it calls at its top: all of them together take
    about 2.5 s of CPU (torch, scipy.signal, trimesh, OMPL), which neither ``saygrasp --help`` nor
    ``saygrasp parse`` should pay for the simulator. So only the chosen subcommand's module loads.
    """
    parser = argparse.ArgumentParser(
        prog="saygrasp",
        description="Say what to pick up; a robot arm finds it, estimates its pose and grasps it.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    if command is None:
        for name, (_, line) in COMMANDS.items():
            subparsers.add_parser(name, help=line, add_help=False)
    else:
        importlib.import_module(COMMANDS[command][0]).register(subparsers)
    return parser


def _command_of(argv: list[str]) -> str | None:
    """The subcommand ``argv`` names, if it is one of ours (options before it are the global ones;
    a ``--help`` among them asks for the whole list)."""
    for arg in argv:
        if arg in ("-h", "--help"):
            return None
        if not arg.startswith("-"):
            return arg if arg in COMMANDS else None
    return None


def main(argv: list[str] | None = None) -> int:
    # MuJoCo picks its GL backend at import time: choose (EGL, else OSMesa) before any stage imports it.
    ensure_gl_backend()
    parser = build_parser(_command_of(sys.argv[1:] if argv is None else argv))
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
