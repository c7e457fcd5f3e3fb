name: no_mesh_packed
description: >
  Objects with no model, packed layout: the clutter protocol (clutter_packed) with 5 upright
  objects a round, 2 of them from unlisted_pool, which the simulator has and the pipeline's
  library lacks. A request for one of those names it by colour, and by place among the objects
  of its colour when another shares it ("pick up the leftmost yellow thing"; eval/unlisted.py);
  the others are asked for by name. Perception finds it from depth and colour, describes it and
  grasps the shape it sees (perception/pose_observed.py). Reported apart for the unlisted
  requests: right object when the arm moved, wrong object moved, grasp and request success.
protocol: clutter
layout: packed
robot: panda
seed: 21
rounds: 10
objects_per_round: 5
object_pool: [apple, orange, cup, bottle, marker, cereal_box, ball, phone, soda_bottle, bowl, toy_figure]
unlisted_pool: [banana, can, toy_block, sponge, lemon, remote, mug, spoon]
unlisted_per_round: 2
anchors:
  "grasp success rate (%)": 87.9
