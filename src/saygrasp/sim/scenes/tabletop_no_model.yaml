# Objects the robot has no model of: the banana, the yellow block and the blue can are in the
# world but not in the robot's library (library: false). Ask for them by what you see:
#   saygrasp run --scene tabletop_no_model --say "pick up the leftmost yellow thing"
#   saygrasp run --scene tabletop_no_model --say "pick up the blue cylinder"
#   saygrasp run --scene tabletop_no_model --say "pick up the yellow thing right of the mug"
robot: {name: panda}
cameras:
  - {name: front, position: [1.2, 0.0, 0.75], look_at: [0.5, 0.0, 0.0]}
objects:
  - {name: mug, colour: white, position: [0.52, 0.0], yaw_deg: 90}
  - {name: apple, colour: red, position: [0.50, -0.15]}
  - {name: apple, colour: green, position: [0.64, -0.08]}
  - {name: can, colour: blue, position: [0.40, 0.08], library: false}
  - {name: toy_block, colour: yellow, position: [0.40, -0.25], yaw_deg: 20, library: false}
  - {name: banana, colour: yellow, position: [0.65, 0.17], yaw_deg: 30, library: false}
