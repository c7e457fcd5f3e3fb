"""A candidate known as the named object only because its model registers to a glimpse of it
(``perception.doubt.glimpsed``): any model of that colour explains a fragment, so the view must show
enough of the named model (``ObjectPose.shown``) before the arm goes for it.

Tests may read the simulator's ground truth; perception does not.
"""

from __future__ import annotations

import numpy as np
import pytest

from saygrasp.core.command import Command, NounPhrase
from saygrasp.perception import perceive
from saygrasp.sim import ground_truth
from saygrasp.sim.scene_file import parse_scene
from saygrasp.sim.world import World

# clutter_heap round 3 (seed 867519817) before its fifth request, "pick up the black phone": the phone lies
# hidden under the cereal box and the bowl; of the black remote only its end shows past the box. Before the
# rule, perception took that end for the phone (registered at 0.86-0.90) and the arm went for it.
HEAP = """
robot: {name: panda}
objects:
  - {name: cup, instance: obj0, colour: white, position: [0.4723, -0.2178, 0.0276], quat_wxyz: [0.5046, -0.2121, 0.6276, -0.5536]}
  - {name: remote, instance: obj1, colour: black, position: [0.4243, -0.0056, -0.0002], quat_wxyz: [-0.0301, 0.0042, -0.0016, 0.9995]}
  - {name: toy_block, instance: obj2, colour: yellow, position: [0.4878, 0.0269, -0.0005], quat_wxyz: [0.6028, 0.0002, -0.0024, 0.7979]}
  - {name: marker, instance: obj3, colour: green, position: [0.5656, -0.1224, 0.0199], quat_wxyz: [-0.0010, 0.0500, 0.9987, 0.0115]}
  - {name: phone, instance: obj4, colour: black, position: [0.4933, -0.0328, 0.0359], quat_wxyz: [-0.2525, 0.6446, 0.7140, 0.1047]}
  - {name: cereal_box, instance: obj5, colour: green, position: [0.5171, 0.0192, 0.0844], quat_wxyz: [-0.4644, 0.5617, -0.5276, 0.4363]}
  - {name: mug, instance: obj6, colour: yellow, position: [0.4589, -0.0207, 0.0970], quat_wxyz: [0.4815, 0.8193, 0.2453, -0.1916]}
  - {name: bowl, instance: obj7, colour: red, position: [0.5502, -0.1268, 0.0828], quat_wxyz: [0.1244, 0.7501, -0.6375, 0.1245]}
  - {name: ball, instance: obj8, colour: red, position: [0.5219, -0.1954, 0.0184], quat_wxyz: [0.6664, -0.5421, -0.0875, -0.5043]}
  - {name: banana, instance: obj10, colour: yellow, position: [0.5042, -0.0738, 0.1279], quat_wxyz: [0.1330, 0.6739, 0.6550, 0.3147]}
  - {name: spoon, instance: obj11, colour: grey, position: [0.4424, 0.0246, 0.0373], quat_wxyz: [-0.0823, -0.2630, 0.1665, 0.9467]}
"""


@pytest.fixture(scope="module")
def heap(library):
    with World.from_scene(parse_scene(HEAP), library, settle_s=0.0) as world:
        frame = world.render_rgbd()
        seg, ids = ground_truth.segmentation(world)
    return frame, seg, ids


def _command(name: str, colour: str) -> Command:
    return Command("pick", NounPhrase(name, colours=(colour,), object_names=(name,), grounding_scores=(1.0,),
                                      words=f"the {colour} {name}"))


def _seen_as(result, seg, ids) -> str | None:
    """The instance most of the chosen proposal's pixels belong to."""
    if result.target_index is None:
        return None
    values, counts = np.unique(seg[result.proposals[result.target_index].mask], return_counts=True)
    return ids.get(int(values[np.argmax(counts)]))


def test_the_end_of_a_remote_under_a_box_is_not_taken_for_the_phone_asked_for(library, heap):
    frame, seg, ids = heap
    result = perceive(frame, _command("phone", "black"), library)
    assert _seen_as(result, seg, ids) in (None, "obj4"), result.reason  # never the remote (obj1)
    assert result.status == "not_found" and "too little" in result.reason


def test_an_object_in_plain_view_shows_most_of_its_model(library, heap):
    frame, seg, ids = heap
    result = perceive(frame, _command("cereal_box", "green"), library)
    assert result.status == "ok" and _seen_as(result, seg, ids) == "obj5"
    assert result.pose.shown > 0.6
