name: no_mesh_unseen_packed
description: >
  Generated objects without meshes, packed layout, depth noise on: the clutter protocol
  (clutter_packed) with 5 objects a round, 2-3 of them drawn from the generator (objects/unseen.py)
  with seeds from the development range and marked library: false: the simulator has them, the
  pipeline's library does not. A request for one names it by colour, and by place among the objects
  of its colour when another shares it ("pick up the leftmost yellow thing"; eval/unlisted.py);
  perception finds, shapes and grasps what it sees (perception/pose_observed.py). Reported apart for
  those requests (no model: right object when the arm moved, wrong object moved, grasp and request
  success). Targets: right object >= 90 %, grasp success >= 85 %.
protocol: clutter
layout: packed
robot: panda
seed: 33
rounds: 10
objects_per_round: 5
depth_noise: d435
lighting: varied  # sim/lighting.py; --lighting fixed gives the default lights
object_pool: [apple, banana, orange, lemon, mug, cup, bottle, can, marker, cereal_box, toy_block, sponge, ball, phone, remote, soda_bottle, bowl, spoon, toy_figure]
# objects/unseen.py DEV_SEEDS; TEST_SEEDS (100000-109999) are kept for the final check.
unseen_seeds: [0, 10000]
unseen_per_round: [2, 3]
unseen_listed: false
