"""``saygrasp serve``: the session in the browser (``saygrasp.web``), on one local port.

The port is bound before the models load, so a port in use fails at once with a line naming it (exit
2). Then the models load, ONE line with the page's URL and its random token goes to stdout, and uvicorn
serves until Ctrl-C, which halts the arm and ends the server (exit 130, as ``saygrasp session``).
"""

from __future__ import annotations

import argparse
import errno
import ipaddress
import secrets
import signal
import socket
import sys

import uvicorn

from saygrasp.app.session import Session
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.errors import SaygraspError
from saygrasp.objects.library import ObjectLibrary
from saygrasp.web.app import create_app
from saygrasp.web.engine import Engine

EXIT_INTERRUPTED = 130


class _Server(uvicorn.Server):
    """uvicorn's server, noting the signals that stopped it: after a graceful shutdown it re-raises them to
    the handler it found, and under ``asyncio.run`` that is asyncio's, which can end the run without a
    KeyboardInterrupt (Ctrl-C then exited 0: the browser test, once in CI)."""

    def __init__(self, config: uvicorn.Config) -> None:
        super().__init__(config)
        self.stopped_by: list[int] = []

    def handle_exit(self, sig: int, frame) -> None:
        self.stopped_by.append(sig)
        super().handle_exit(sig, frame)
LOCAL_HOSTS = frozenset({"127.0.0.1", "localhost", "::1"})


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("serve", help=help_of("serve"),
                              description="Serves a web page over one session: camera, depth, 3D view, "
                                          "push-to-talk, typed commands, questions with clickable answers, "
                                          "a stop button. Prints the page's URL (with its token) and serves "
                                          "until Ctrl-C.")
    p.add_argument("--scene", type=cli_types.scene_file, required=True,
                   help="scene YAML or a built-in scene name, simulated (see docs/scene_format.md)")
    p.add_argument("--robot", choices=("panda", "ur5e"), help="override the scene's robot")
    p.add_argument("--camera", help="camera name (default: the scene's first camera)")
    cli_types.add_library_option(p)
    p.add_argument("--port", type=cli_types.bounded_int(0, 65535), default=8765,
                   help="TCP port (default 8765; 0 picks a free one)")
    p.add_argument("--host", default="127.0.0.1",
                   help="address to listen on (default 127.0.0.1: this machine only; another one warns)")
    p.add_argument("--pace", type=float, default=1.0,
                   help="simulated motion speed against the clock: 1 = real time, to watch it (default); "
                        "0 = as fast as it computes")
    p.set_defaults(func=_cmd_serve)


def bind(host: str, port: int) -> socket.socket:
    """A listening socket on host:port, or a ``SaygraspError`` naming the port."""
    try:
        family = socket.AF_INET6 if ipaddress.ip_address(host).version == 6 else socket.AF_INET
    except ValueError:
        family = socket.AF_INET  # a name such as localhost
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # reuse a port left in TIME_WAIT only
        sock.bind((host, port))
        sock.listen(64)
    except OSError as err:
        sock.close()
        if err.errno == errno.EADDRINUSE:
            raise SaygraspError(f"port {port} on {host} is in use (another saygrasp serve or another program)",
                                f"stop that program or pick another port, e.g. --port {port + 1 if port else 8766}") from None
        if err.errno == errno.EACCES:
            raise SaygraspError(f"no permission to listen on port {port}", "use a port above 1023") from None
        raise SaygraspError(f"cannot listen on {host}:{port} ({err.strerror or err})",
                            "check --host: an address of this machine, e.g. 127.0.0.1") from None
    return sock


def url_host(host: str) -> str:
    if host in ("0.0.0.0", "::"):
        return "127.0.0.1"
    return f"[{host}]" if ":" in host else host


def _cmd_serve(args: argparse.Namespace) -> int:
    if args.pace < 0:
        raise SaygraspError(f"--pace {args.pace} is below 0", "use 1 for real time, 0 for as fast as it computes")
    if args.host not in LOCAL_HOSTS:
        print(f"warning: serving on {args.host}: anyone who can reach this machine there and has the URL "
              "(with its token) can move the arm", file=sys.stderr)
    sock = bind(args.host, args.port)
    library = ObjectLibrary.from_folders(*args.library) if args.library else ObjectLibrary.builtin()
    try:
        session = Session(args.scene, library, robot=args.robot, camera=args.camera, pace=args.pace or None)
        engine = Engine(session)
    except BaseException:
        sock.close()
        raise
    try:
        setup = engine.start(speech=True)
        token = secrets.token_urlsafe(24)
        port = sock.getsockname()[1]
        print(f"models loaded in {setup:.1f} s; open the page below (Ctrl-C to stop)", file=sys.stderr)
        print(f"http://{url_host(args.host)}:{port}/?token={token}", flush=True)
        config = uvicorn.Config(create_app(engine, token), log_level="warning", timeout_graceful_shutdown=2,
                                ws_max_size=64 * 1024)
        # uvicorn re-raises the signal that stopped it: SIGINT as KeyboardInterrupt (below), SIGTERM
        # as this exit, so that the arm is halted and the upload folder removed either way.
        signal.signal(signal.SIGTERM, lambda *_: sys.exit(128 + signal.SIGTERM))
        server = _Server(config)
        server.run(sockets=[sock])
        if signal.SIGINT in server.stopped_by:  # handed back to asyncio's own handler, which may end quietly
            raise KeyboardInterrupt
    except KeyboardInterrupt:
        engine.stop()
        print("interrupted: the arm is stopped", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        engine.close()
        sock.close()
    return 0
