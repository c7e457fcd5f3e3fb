"""``saygrasp perceive SCENE --say "pick up the red apple" --out DIR``: one view, one command, one picture.

Builds the scene in the simulator, renders the RGB-D view, parses the command,
runs perception (which sees only the view, the camera, the command and the
library, less the scene's ``library: false`` objects) and writes ``annotated.png`` and ``perception.json``.
"""

from __future__ import annotations

import argparse
import io
import json
import sys
from pathlib import Path

from PIL import Image

from saygrasp.app.outputs import OutputFolder
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.io import atomic_write_bytes, atomic_write_text
from saygrasp.core.spatial import SpeakerFrame
from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.annotate import annotate
from saygrasp.perception.pipeline import perceive
from saygrasp.sim.objects import pipeline_library
from saygrasp.sim.scene_file import BUILTIN_SCENES_DIR, load_scene
from saygrasp.sim.world import World


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser("perceive", help=help_of("perceive"))
    p.add_argument("scene", type=Path, help="scene file, or a built-in scene name (saygrasp scene list)")
    p.add_argument("--say", required=True, type=cli_types.text_argument,
                   help='the command as text, e.g. "pick up the red apple left of the mug"')
    p.add_argument("--out", type=Path, required=True, help="output folder for annotated.png and perception.json")
    p.add_argument("--camera", default=None, help="camera name (default: the scene's first)")
    p.add_argument("--seed", type=cli_types.seed, default=None, help="placement seed (default: the scene's)")
    cli_types.add_library_option(p)
    p.add_argument("--robot-view", action="store_true", help='read "left"/"front" from the robot\'s side, not the speaker\'s')
    p.set_defaults(func=_perceive)


def _resolve_scene(path: Path) -> Path:
    if path.exists():
        return path
    for cand in (BUILTIN_SCENES_DIR / f"{path}.yaml", BUILTIN_SCENES_DIR / path.name):
        if cand.exists():
            return cand
    return path  # load_scene reports the missing file


def _perceive(args: argparse.Namespace) -> int:
    library = ObjectLibrary.from_folders(*args.library) if args.library else ObjectLibrary.builtin()
    scene = load_scene(_resolve_scene(args.scene), library)
    scene.camera(args.camera)  # an unknown camera fails here, naming the scene's cameras
    out = OutputFolder.open(args.out, "perceive")
    if out.redirected:
        print(f"note: {out.note()}", file=sys.stderr)
    out.clear_previous()
    known = pipeline_library(scene, library)  # the world has every object, perception not the unlisted ones
    command = parse(args.say, known)
    speaker = SpeakerFrame.robot_view() if args.robot_view else SpeakerFrame()
    with World.from_scene(scene, library, seed=args.seed) as world:
        frame = world.render_rgbd(args.camera)
    result = perceive(frame, command, known, speaker)
    png = io.BytesIO()
    Image.fromarray(annotate(frame, result, args.say)).save(png, format="PNG")
    atomic_write_bytes(out.file("annotated.png"), png.getvalue())
    report = {"command": command.to_dict(), **result.to_dict()}
    atomic_write_text(out.file("perception.json"), json.dumps(report, indent=1, default=str))
    line = f"{result.status}: {result.reason}"
    if result.pose is not None:
        t = result.pose.t
        line += f"; pose of {result.pose.object_name} at ({t[0]:.3f}, {t[1]:.3f}, {t[2]:.3f}) m, fitness {result.pose.fitness:.2f}"
    print(line)
    print(out.path / "annotated.png")
    print(out.path / "perception.json")
    return 0 if result.status == "ok" else 1
