"""Save a camera frame as a frame folder, then run the whole pipeline on that folder: planning only.

    python examples/run_on_frame.py [OUT_DIR] ["pick up the red apple left of the mug"]

A frame folder (rgb.png, depth.npy, camera.json: docs/frame_format.md) is what a real camera gives
(``saygrasp capture``). Here the demo scene renders it. ``run_frame`` without a robot host is a dry
run: perception, grasp and collision-free motion are planned, nothing moves, and the commands a
real arm would receive go to ``commands.json`` beside the report.
"""

from __future__ import annotations

import json
import sys
import tempfile
from importlib import resources
from pathlib import Path

import saygrasp.sim  # noqa: F401  first: it picks MuJoCo's headless GL backend before mujoco loads
from saygrasp.app.frame_run import run_frame
from saygrasp.core.frame_io import write_frame
from saygrasp.objects.library import ObjectLibrary
from saygrasp.sim.scene_file import load_scene
from saygrasp.sim.world import World

DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))


def main(out: Path, text: str) -> int:
    library = ObjectLibrary.builtin()
    scene = load_scene(DEMO_SCENE, library)
    with World.from_scene(scene, library) as world:
        camera = scene.camera("front")
        write_frame(world.render_rgbd(camera.name), out / "frame", camera.name, camera.fovy_deg,
                    robot="panda", joints=world.arm_qpos(), T_world_base=scene.robot.T_world_base)
    result = run_frame(out / "frame", out / "run", say=text)  # no host: plan only, the arm stays put
    print(f"{result.status} at {result.stage}: {result.reason}")
    if result.plan is not None:
        print(f"grasp: {result.plan.grasp.kind}, candidate {result.plan.grasp_index}, "
              f"planned in {result.plan.planning_time:.2f} s")
    if result.status == "planned" and result.out is not None:
        commands = json.loads((result.out.path / "commands.json").read_text())
        print(f"{len(commands)} commands a robot would receive: {result.out.path / 'commands.json'}")
    return 0 if result.status == "planned" else 1


if __name__ == "__main__":
    folder = Path(sys.argv[1]) if len(sys.argv) > 1 else Path(tempfile.mkdtemp(prefix="saygrasp-frame-"))
    sys.exit(main(folder, " ".join(sys.argv[2:]) or "pick up the red apple left of the mug"))
