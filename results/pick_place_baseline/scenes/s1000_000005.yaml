# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal occupied by b2; reach model: b1 by the left arm only, the goal by the right arm only
name: s1000_000005
domain: pick_place
world:
  name: s1000_000005
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [-0.538, 0.3567, 0.0287], rpy: [0, 0, 0.253]}, shapes: [{shape: {type: box, size: [0.0375, 0.0691, 0.0574]}}]}
    - {name: b2, parent: table, pose: {xyz: [0.8837, 0.2895, 0.0365], rpy: [0, 0, 0.175]}, shapes: [{shape: {type: box, size: [0.0771, 0.0729, 0.073]}}]}
regions:
  goal: {surface: table, center: [0.8837, 0.2895], half: [0.0558, 0.0558]}
goal: {object: b1, region: goal}
