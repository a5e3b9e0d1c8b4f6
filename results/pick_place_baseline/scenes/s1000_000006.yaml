# one planning scene: a world, regions, a goal
# sampled (dvr scenes sample, docs/planning_scenes.md): 2 objects, goal occupied by b2; reach model: b1 by both arms, the goal by the right arm only
name: s1000_000006
domain: pick_place
world:
  name: s1000_000006
  frames: [ {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]} ]
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_,  parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [0.1638, 0.0757, 0.02345], rpy: [0, 0, -0.954]}, shapes: [{shape: {type: box, size: [0.0764, 0.0579, 0.0469]}}]}
    - {name: b2, parent: table, pose: {xyz: [0.147, 0.3692, 0.04315], rpy: [0, 0, -0.389]}, shapes: [{shape: {type: box, size: [0.0643, 0.0503, 0.0863]}}]}
regions:
  goal: {surface: table, center: [0.147, 0.3692], half: [0.0538, 0.0538]}
goal: {object: b1, region: goal}
