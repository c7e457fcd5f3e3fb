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
import sys

from saygrasp.errors import SaygraspError

# Order = order in `saygrasp --help`.
COMMAND_MODULES = (
    "saygrasp.pipeline_commands",  # demo, run, bench
    "saygrasp.sim.commands",  # scene check / render
    "saygrasp.objects.commands",  # objects list / show
    "saygrasp.speech.commands",  # listen
    "saygrasp.language.commands",  # parse
    "saygrasp.perception.commands",  # perceive
    "saygrasp.sensors.commands",  # capture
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
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.DEBUG if args.verbose else logging.INFO,
        format="%(levelname)s %(name)s: %(message)s",
    )
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except SaygraspError as err:
        fix = f" Fix: {err.fix}" if err.fix else ""
        print(f"error: {err.problem}.{fix}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # `saygrasp ... | head`: the reader left; not an error of ours
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    raise SystemExit(main())
