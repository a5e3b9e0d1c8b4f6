# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal occupied by b2; reach model: b1 by both arms, the goal by the left arm only
name: s1000_000000
domain: pick_place
world:
  name: s1000_000000
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [-0.1783, -0.0734, 0.0478], rpy: [0, 0, -1.139]}, shapes: [{shape: {type: box, size: [0.0494, 0.0567, 0.0956]}}]}
    - {name: b2, parent: table, pose: {xyz: [-0.9279, 0.0788, 0.04585], rpy: [0, 0, 0.469]}, shapes: [{shape: {type: box, size: [0.0549, 0.0361, 0.0917]}}]}
regions:
  goal: {surface: table, center: [-0.9279, 0.0788], half: [0.0513, 0.0513]}
goal: {object: b1, region: goal}
