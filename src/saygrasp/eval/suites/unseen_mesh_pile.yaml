name: unseen_mesh_pile
description: >
  Generated objects with their meshes, pile layout, depth noise on: the clutter protocol
  (clutter_pile) with 5 objects a round, 2-3 of them drawn from the generator (objects/unseen.py:
  superquadrics, compounds of convex primitives, noisy scan-like solids) with seeds from the
  development range. The pipeline's library holds their meshes; a request names one by its colour
  and its made-up noun ("pick up the red gizmo"). Reported apart for those requests (generated:
  right object when the arm moved, grasp and request success). Targets: right object >= 95 %,
  grasp success >= 95 %.
protocol: clutter
layout: pile
robot: panda
seed: 32
rounds: 10
objects_per_round: 5
depth_noise: d435
lighting: varied  # sim/lighting.py; --lighting fixed gives the default lights
object_pool: [apple, banana, orange, lemon, mug, cup, bottle, can, marker, cereal_box, toy_block, sponge, ball, phone, remote, soda_bottle, bowl, spoon, toy_figure]
# objects/unseen.py DEV_SEEDS; TEST_SEEDS (100000-109999) are kept for the final check.
unseen_seeds: [0, 10000]
unseen_per_round: [2, 3]
unseen_listed: true
