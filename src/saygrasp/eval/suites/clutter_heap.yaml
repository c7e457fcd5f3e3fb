name: clutter_heap
description: >
  Issue 20's heap: the pile layout with 12 objects dropped one on the other a round, so the object
  asked for is often under or behind others. Each turn "pick up the <colour> <object>" names a
  remaining object; the robot may set aside or push what is in the way, look again and grasp again
  (app.clear_way). Counted as clutter_pile (GIGA's protocol): request success rate = target
  extracted / requests; actions per successful request are also reported by how many objects were
  on the table when it was asked. Anchor: Mechanical Search (Danielczuk et al., 2019) extracted the
  target from heaps of 10-20 objects in over 95 % of trials, with push, suction and grasp.
protocol: clutter
layout: pile
robot: panda
seed: 5
rounds: 10
# Realistic sensing by default: a D435's depth errors and the lights drawn per round;
# --depth-noise none --lighting fixed gives exact depth and the default lights.
depth_noise: d435
lighting: varied
objects_per_round: 12
object_pool: [apple, banana, orange, lemon, mug, cup, bottle, can, marker, cereal_box, toy_block, sponge, ball, phone, remote, soda_bottle, bowl, spoon, toy_figure]
anchors:
  "request success rate (%)": 95.0
