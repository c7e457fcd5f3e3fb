name: seed2_table
description: >
  Like the second paper's Fig. 17: 20 scenes of 2-5 everyday objects, each run
  once with the command as text (training SR) and once as synthesised speech
  (testing SR). tp&spec SR is grasp success when the right object was chosen;
  others SR is choosing the right object; total SR is over all runs.
protocol: seed2_table
robot: ur5e
seed: 11
scenes: 20
objects_per_scene: [2, 5]
# Objects a parallel gripper can pick as they rest (book, plate and wide_box, lying flat or too
# wide, are refused with a reason: tests cover that; they stay out of the target pools).
object_pool: [apple, banana, orange, lemon, mug, cup, bottle, can, marker, cereal_box, toy_block, sponge, ball, phone, remote, soda_bottle, bowl]
speech: {voices: [en-us, en-gb, en-us+f3], speeds: [150, 175]}
anchors:
  "total SR (%)": 88.0
  "training SR: text input (%)": 90.0
  "testing SR: speech input (%)": 87.0
  "tp&spec SR: pose and grasp only (%)": 86.0
  "others SR: recognition only (%)": 89.0
  "operation time mean (s)": 66.8
  # The paper's 66.8 s includes the arm moving: like for like it is our thinking + motion on the sim clock.
  "total, speech end -> lifted (s)": 66.8
  "operation time SD (s)": 10.4
