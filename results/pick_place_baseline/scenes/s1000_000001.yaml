# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal free; reach model: b1 by the left arm only, the goal by the left arm only
name: s1000_000001
domain: pick_place
world:
  name: s1000_000001
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [-0.9684, 0.0245, 0.02155], rpy: [0, 0, -0.948]}, shapes: [{shape: {type: box, size: [0.0632, 0.0636, 0.0431]}}]}
    - {name: b2, parent: table, pose: {xyz: [0.3894, 0.3444, 0.03145], rpy: [0, 0, 0.809]}, shapes: [{shape: {type: box, size: [0.0434, 0.0449, 0.0629]}}]}
regions:
  goal: {surface: table, center: [-0.7447, 0.3805], half: [0.0526, 0.0526]}
goal: {object: b1, region: goal}
