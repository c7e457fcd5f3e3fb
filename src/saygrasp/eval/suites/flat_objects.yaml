name: flat_objects
description: >
  Issue 20's flat objects: a book, a plate, a cereal box on its face and a bowl upside down, each
  alone and among three others, one request each (the default table and front camera). Each is
  wider than either hand opens in every horizontal direction and leaves no room under it. The robot
  slides it over a table edge and takes it across its thickness there (docs/clear_the_way.md); with
  --no-slide-flat it refuses.
protocol: episodes
robot: panda
episodes:
  - id: book-alone
    scene: {robot: {name: panda}, objects: [{name: book, colour: red, instance: target, position: [0.5, 0.0], yaw_deg: 20}]}
    say: pick up the red book
    expected: target
  - id: book-among-others
    scene: {robot: {name: panda}, objects: [{name: book, colour: red, instance: target, position: [0.5, 0.0], yaw_deg: 20}, {name: apple, colour: green, position: [0.40, -0.22]}, {name: can, colour: red, position: [0.62, 0.22]}, {name: mug, colour: white, position: [0.36, 0.20], yaw_deg: 90}]}
    say: pick up the red book
    expected: target
  - id: plate-alone
    scene: {robot: {name: panda}, objects: [{name: plate, colour: white, instance: target, position: [0.5, 0.0]}]}
    say: pick up the white plate
    expected: target
  - id: plate-among-others
    scene: {robot: {name: panda}, objects: [{name: plate, colour: white, instance: target, position: [0.5, 0.0]}, {name: apple, colour: green, position: [0.40, -0.22]}, {name: can, colour: red, position: [0.62, 0.22]}, {name: mug, colour: white, position: [0.36, 0.20], yaw_deg: 90}]}
    say: pick up the white plate
    expected: target
  - id: cereal_box_on_its_face-alone
    scene: {robot: {name: panda}, objects: [{name: cereal_box, colour: yellow, instance: target, position: [0.5, 0.0], quat_wxyz: [0.7071068, 0.7071068, 0, 0]}]}
    say: pick up the yellow cereal box
    expected: target
  - id: cereal_box_on_its_face-among-others
    scene: {robot: {name: panda}, objects: [{name: cereal_box, colour: yellow, instance: target, position: [0.5, 0.0], quat_wxyz: [0.7071068, 0.7071068, 0, 0]}, {name: apple, colour: green, position: [0.40, -0.22]}, {name: can, colour: red, position: [0.62, 0.22]}, {name: mug, colour: white, position: [0.36, 0.20], yaw_deg: 90}]}
    say: pick up the yellow cereal box
    expected: target
  - id: bowl_upside_down-alone
    scene: {robot: {name: panda}, objects: [{name: bowl, colour: blue, instance: target, position: [0.5, 0.0], quat_wxyz: [0, 1, 0, 0]}]}
    say: pick up the blue bowl
    expected: target
  - id: bowl_upside_down-among-others
    scene: {robot: {name: panda}, objects: [{name: bowl, colour: blue, instance: target, position: [0.5, 0.0], quat_wxyz: [0, 1, 0, 0]}, {name: apple, colour: green, position: [0.40, -0.22]}, {name: can, colour: red, position: [0.62, 0.22]}, {name: mug, colour: white, position: [0.36, 0.20], yaw_deg: 90}]}
    say: pick up the blue bowl
    expected: target
