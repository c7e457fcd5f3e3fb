"""Ranked grasps for a perceived object: perceive the blue can in the demo scene, then plan grasps.

    python examples/plan_grasp.py ["grab the blue can"]

Shows the grasp stage: from the registered pose, the library's mesh, the observed points around
the object and the gripper's geometry, candidates are generated, checked for collisions and the
gripper's width limit, and ranked best first.
"""

from __future__ import annotations

import sys
from importlib import resources
from pathlib import Path

import saygrasp.sim  # noqa: F401  first: it picks MuJoCo's headless GL backend before mujoco loads
from saygrasp.grasp.plan import plan_grasps
from saygrasp.language.parse import parse
from saygrasp.objects.library import ObjectLibrary
from saygrasp.perception.pipeline import perceive
from saygrasp.sim.scene_file import load_scene
from saygrasp.sim.world import World

DEMO_SCENE = Path(str(resources.files("saygrasp.assets").joinpath("demo_scene.yaml")))


def main(text: str) -> int:
    library = ObjectLibrary.builtin()
    with World.from_scene(load_scene(DEMO_SCENE, library), library) as world:
        frame, gripper = world.render_rgbd("front"), world.robot.gripper
    perception = perceive(frame, parse(text, library), library)
    if perception.pose is None or perception.table is None:
        print(f"nothing to grasp: {perception.reason}", file=sys.stderr)
        return 1
    pose = perception.pose
    grasps = plan_grasps(pose, library.mesh(pose.object_name), perception.scene_points_world,
                         perception.table.height, gripper)
    print(f"{len(grasps.candidates)} grasps for the {pose.object_name} "
          f"({grasps.n_generated} generated, {grasps.n_checked} checked)")
    for g in grasps.candidates[:3]:
        print(f"  {g.kind}: score {g.score:.2f}, opening {1000 * g.opening:.0f} mm, "
              f"object width {1000 * g.object_width:.0f} mm, "
              f"approach {g.T_world_tcp[:3, 2].round(2)}")
    return 0 if grasps.candidates else 1


if __name__ == "__main__":
    sys.exit(main(" ".join(sys.argv[1:]) or "grab the blue can"))
