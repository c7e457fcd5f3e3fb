"""The subcommands: which ``cli`` module registers each, and the one line ``saygrasp --help`` shows.

``cli.main`` lists them from here without importing the modules (each imports the stages it
calls, seconds of start-up), and each module's ``register`` takes its line from here.
Order = order in ``saygrasp --help``.
"""

from __future__ import annotations

COMMANDS: dict[str, tuple[str, str]] = {
    "demo": ("saygrasp.cli.pipeline", "run the built-in scene and spoken command end to end"),
    "run": ("saygrasp.cli.pipeline", "run one command on a scene file (simulated) or a recorded RGB-D frame"),
    "session": ("saygrasp.cli.session",
                "talk to the simulated arm: one command or answer per line of stdin, the world kept between turns"),
    "serve": ("saygrasp.cli.serve",
              "the session in the browser: camera, 3D view, push-to-talk, questions to click, a stop button"),
    "bench": ("saygrasp.cli.pipeline", "run a benchmark suite and print the papers' metrics"),
    "scene": ("saygrasp.cli.scene", "check or render a scene file"),
    "objects": ("saygrasp.cli.objects", "list and show the object library; add your own mesh"),
    "listen": ("saygrasp.cli.listen",
               "transcribe a spoken command (WAV/FLAC/OGG) and print it with its parsed Command as JSON"),
    "parse": ("saygrasp.cli.parse", "parse an English or Mandarin command into a Command (JSON)"),
    "perceive": ("saygrasp.cli.perceive",
                 "find the object a command means in a scene's RGB-D view and estimate its pose"),
    "capture": ("saygrasp.cli.capture", "save one RGB-D frame from a RealSense camera as a frame folder"),
}


def help_of(command: str) -> str:
    """The one-line help of ``command``."""
    return COMMANDS[command][1]
