# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal occupied by b2; reach model: b1 by the right arm only, the goal by the left arm only
name: s1000_000003
domain: pick_place
world:
  name: s1000_000003
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [0.616, 0.3431, 0.0558], rpy: [0, 0, 0.748]}, shapes: [{shape: {type: box, size: [0.0512, 0.068, 0.1116]}}]}
    - {name: b2, parent: table, pose: {xyz: [-0.9051, -0.096, 0.03365], rpy: [0, 0, -1.238]}, shapes: [{shape: {type: box, size: [0.0368, 0.0445, 0.0673]}}]}
regions:
  goal: {surface: table, center: [-0.9051, -0.096], half: [0.0542, 0.0542]}
goal: {object: b1, region: goal}
