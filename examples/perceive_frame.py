"""Render the built-in demo scene's camera view and find the object a command means in it.

    python examples/perceive_frame.py ["pick up the red apple left of the mug"]

Shows the perception stage: it gets one RGB-D frame (with the camera's intrinsics and pose),
the parsed command and the object library, never the simulator's ground truth, and returns
the chosen instance, its matching score and its 6D pose.
"""

from __future__ import annotations

import sys
from importlib import resources
from pathlib import Path

import saygrasp.sim  # noqa: F401  first: it picks MuJoCo's headless GL backend before mujoco loads
from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.pipeline import perceive
from saygrasp.sim.scene_file import load_scene
from saygrasp.sim.world import World

DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))


def main(text: str) -> int:
    library = ObjectLibrary.builtin()
    with World.from_scene(load_scene(DEMO_SCENE, library), library) as world:
        frame = world.render_rgbd("front")  # what a real RGB-D camera would give: rgb, depth, K, T_world_cam
    result = perceive(frame, parse(text, library), library)
    print(f"{result.status}: {result.reason}")
    print(f"chosen object: {result.target_object} (score {result.target_score:.2f}, "
          f"runner-up {result.runner_up_score:.2f}, {len(result.proposals)} proposals)")
    if result.pose is not None:
        x, y, z = result.pose.t
        print(f"pose: {result.pose.object_name} at ({x:.3f}, {y:.3f}, {z:.3f}) m, fitness {result.pose.fitness:.2f}")
    return 0 if result.status == "ok" else 1


if __name__ == "__main__":
    sys.exit(main(" ".join(sys.argv[1:]) or "pick up the red apple left of the mug"))
