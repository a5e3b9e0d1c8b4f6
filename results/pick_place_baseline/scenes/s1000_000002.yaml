# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal occupied by b2; reach model: b1 by the left arm only, the goal by the left arm only
name: s1000_000002
domain: pick_place
world:
  name: s1000_000002
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [-0.2146, 0.3151, 0.0585], rpy: [0, 0, -1.246]}, shapes: [{shape: {type: box, size: [0.0388, 0.0716, 0.117]}}]}
    - {name: b2, parent: table, pose: {xyz: [-0.55, 0.0645, 0.04215], rpy: [0, 0, 1.249]}, shapes: [{shape: {type: box, size: [0.0393, 0.0479, 0.0843]}}]}
regions:
  goal: {surface: table, center: [-0.55, 0.0645], half: [0.0545, 0.0545]}
goal: {object: b1, region: goal}
