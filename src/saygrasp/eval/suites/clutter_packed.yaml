name: clutter_packed
description: >
  The GIGA/VGN clutter-removal protocol, packed layout: 5 upright objects a round;
  each turn "pick up the <colour> <object>" names a remaining object. As in GIGA, only
  executed grasps are attempts: a request the robot declines without moving asks for
  another object, and the round ends when every remaining object was declined (GIGA:
  no grasp found), the table is clear, or 2 executed grasps in a row failed. Grasp success
  rate = successful grasps / executed grasps; declutter rate = objects removed / objects
  placed; request success rate = successful grasps / requests (declined ones included).
protocol: clutter
layout: packed
robot: panda
seed: 3
rounds: 10
# Realistic sensing by default: a D435's depth errors and the lights drawn per round;
# --depth-noise none --lighting fixed gives exact depth and the default lights.
depth_noise: d435
lighting: varied
objects_per_round: 5
# Objects a parallel gripper can pick as they rest (book, plate and wide_box, lying flat or too
# wide, are refused with a reason: tests cover that; they stay out of the target pools).
object_pool: [apple, banana, orange, lemon, mug, cup, bottle, can, marker, cereal_box, toy_block, sponge, ball, phone, remote, soda_bottle, bowl, spoon, toy_figure]
anchors:
  "grasp success rate (%)": 87.9
  "declutter rate (%)": 86.0
