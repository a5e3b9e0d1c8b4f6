# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal occupied by b2; reach model: b1 by the left arm only, the goal by neither arm
name: s1000_000004
domain: pick_place
world:
  name: s1000_000004
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [-0.6007, 0.0004, 0.05705], rpy: [0, 0, 0.675]}, shapes: [{shape: {type: box, size: [0.076, 0.057, 0.1141]}}]}
    - {name: b2, parent: table, pose: {xyz: [0.8652, 0.3649, 0.02095], rpy: [0, 0, 1.423]}, shapes: [{shape: {type: box, size: [0.0471, 0.0638, 0.0419]}}]}
regions:
  goal: {surface: table, center: [0.8652, 0.3649], half: [0.0524, 0.0524]}
goal: {object: b1, region: goal}
