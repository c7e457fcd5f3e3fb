"""A candidate recognition takes for another listed object is asked about, never taken for the named one."""

from __future__ import annotations

import pytest

from saygrasp.language import parse
from saygrasp.perception import perceive, templates_for
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World


def _view(library, obj: str, colour: str):
    scene = f"""
robot: {{name: panda}}
objects:
  - {{name: {obj}, instance: a, colour: {colour}, position: [0.50, -0.05]}}
  - {{name: apple, instance: b, colour: red, position: [0.45, 0.15]}}
"""
    with World.from_scene(parse_scene(scene), library, settle_s=0.3) as world:
        return world.render_rgbd()


@pytest.mark.parametrize("obj,colour,said", [("bottle", "green", "soda bottle"), ("marker", "blue", "pen")])
def test_the_only_look_alike_of_the_named_object_is_asked_about(library, obj, colour, said):
    # Before, the bottle was taken for "the green soda bottle" (recognition: bottle 0.77, soda bottle 0.32).
    templates = templates_for(library)
    frame = _view(library, obj, colour)
    asked = perceive(frame, parse(f"pick up the {colour} {said}", library), library, templates=templates)
    assert asked.status == "ambiguous" and f"looks more like the {obj}" in asked.reason
    named = perceive(frame, parse(f"pick up the {colour} {obj}", library), library, templates=templates)
    assert named.status == "ok" and named.target_object == obj
    # A phrase naming no kind may mean anything: the bottle is "the green thing".
    assert perceive(frame, parse(f"pick up the {colour} thing", library), library, templates=templates).status == "ok"
