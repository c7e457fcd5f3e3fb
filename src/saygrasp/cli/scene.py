"""``saygrasp scene check FILE`` and ``saygrasp scene render FILE --out DIR``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from saygrasp.app.outputs import OutputFolder
from saygrasp.cli import argtypes as cli_types
from saygrasp.cli.commands import help_of
from saygrasp.core.frame_io import write_frame
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim import ground_truth  # the sim's own CLI may report what it built
from saygrasp.sim.objects import unlisted_names
from saygrasp.sim.scene_file import (
    BUILTIN_SCENES_DIR,
    builtin_scenes,
    check_scene_file,
    load_scene,
)
from saygrasp.sim.world import World

# Perceptually ordered stops (dark blue -> teal -> yellow), a short viridis stand-in.
_DEPTH_STOPS = np.array(
    [[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], dtype=float
)


def register(subparsers: argparse._SubParsersAction) -> None:
    scene = subparsers.add_parser("scene", help=help_of("scene"))
    sub = scene.add_subparsers(dest="scene_command", metavar="SUBCOMMAND", required=True)
    check = sub.add_parser("check", help="validate a scene file: prints ok or every problem with its line")
    check.add_argument("file", type=Path, help="scene file, or a built-in scene name (saygrasp scene list)")
    cli_types.add_library_option(check)
    check.set_defaults(func=_check)
    lst = sub.add_parser("list", help="list the built-in scenes (usable by name instead of a file)")
    lst.set_defaults(func=_list)
    render = sub.add_parser("render", help="build a scene and write a frame folder: rgb.png, depth.npy, depth_preview.png, camera.json")
    render.add_argument("file", type=Path, help="scene file, or a built-in scene name (saygrasp scene list)")
    render.add_argument("--out", type=Path, required=True,
                        help="output folder (one holding files saygrasp did not write gets a new run-<time> folder inside)")
    render.add_argument("--camera", default=None, help="camera name (default: the scene's first)")
    render.add_argument("--seed", type=cli_types.seed, default=None, help="override the placement seed")
    cli_types.add_library_option(render)
    render.set_defaults(func=_render)


def _list(args: argparse.Namespace) -> int:
    for name in builtin_scenes():
        first = (BUILTIN_SCENES_DIR / f"{name}.yaml").read_text().splitlines()[0].lstrip("# ")
        print(f"{name:20s} {first}")
    return 0


def _library(folders: list[Path]) -> ObjectLibrary:
    return ObjectLibrary.from_folders(*folders) if folders else ObjectLibrary.builtin()


def _check(args: argparse.Namespace) -> int:
    scene, issues = check_scene_file(args.file, _library(args.library))
    if issues:
        for issue in issues:
            print(issue, file=sys.stderr)
        print(f"{len(issues)} problem(s) in {args.file}", file=sys.stderr)
        return 2
    assert scene is not None
    n = len(scene.objects)
    if scene.placement is not None and scene.placement.count:
        n = max(n, scene.placement.count)
    robot = f"robot {scene.robot.name}" if scene.robot else "no robot"
    cams = ", ".join(c.name for c in scene.cameras)
    rule = f", placement {scene.placement.layout} (seed {scene.placement.seed})" if scene.placement else ""
    unlisted = sorted(unlisted_names(scene))
    unknown = f", unknown to the robot (library: false): {', '.join(unlisted)}" if unlisted else ""
    print(f"ok: {n} objects, {robot}, camera(s) {cams}{rule}{unknown}")
    return 0


def depth_to_png(depth: NDArray[np.floating]) -> NDArray[np.uint8]:
    """Colour-mapped depth (near = yellow, far = blue); black where there is no depth."""
    valid = np.isfinite(depth)
    out = np.zeros((*depth.shape, 3), dtype=np.uint8)
    if not valid.any():
        return out
    lo, hi = np.percentile(depth[valid], [1, 99])
    x = 1.0 - np.clip((depth[valid] - lo) / max(hi - lo, 1e-6), 0, 1)
    pos = x * (len(_DEPTH_STOPS) - 1)
    i = np.minimum(pos.astype(int), len(_DEPTH_STOPS) - 2)
    f = (pos - i)[:, None]
    out[valid] = np.round(_DEPTH_STOPS[i] * (1 - f) + _DEPTH_STOPS[i + 1] * f).astype(np.uint8)
    return out


def _render(args: argparse.Namespace) -> int:
    library = _library(args.library)
    scene = load_scene(args.file, library)
    cam = scene.camera(args.camera)
    out = OutputFolder.open(args.out, "frame")
    if out.redirected:
        print(f"note: {out.note()}", file=sys.stderr)
    out.clear_previous()
    with World.from_scene(scene, library, seed=args.seed) as world:
        frame = world.render_rgbd(cam.name)
        robot = scene.robot
        paths = write_frame(frame, out.claim_all(), cam.name, cam.fovy_deg, depth_preview=depth_to_png(frame.depth),
                            robot=robot.name if robot is not None else None,
                            joints=world.arm_qpos() if robot is not None else None,
                            T_world_base=robot.T_world_base if robot is not None else None)
        print(f"{len(world.instances)} objects: {', '.join(world.instance_names)}")
        if world.layout is not None:
            frac = ground_truth.visible_fraction(world, cam.name, world.layout.target)
            print(f"occluded: {world.layout.target} behind {world.layout.occluder}, {100 * frac:.0f}% visible from {cam.name}")
    for p in paths:
        print(p)
    return 0
