# Five boxes. b1 (5 x 5 x 8 cm) lies in front of the right arm, four other boxes stand around the
# table (none on the goal, none in b1's way). Shortest solution, by hand: 2 actions,
#   (grasp right b1 mK) (place right b1 goal)
# (the other boxes only add branches to the tree: 5 boxes give 20 grasps per arm and state).
name: five_boxes
domain: pick_place
world:
  name: five_boxes
  frames:
    - name: table
      parent: world
      pose: {xyz: [0, 0, 0.6]}
      shapes:
        - {name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}
  robots:
    - {urdf: "dvr:panda.urdf", prefix: left_, parent: table, pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
    - {urdf: "dvr:panda.urdf", prefix: right_, parent: table, pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    - {name: b1, parent: table, pose: {xyz: [0.7, 0.0, 0.04], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.08]}}]}
    - {name: b2, parent: table, pose: {xyz: [-0.6, 0.1, 0.05], rpy: [0, 0, 0.3]}, shapes: [{shape: {type: box, size: [0.06, 0.04, 0.1]}}]}
    - {name: b3, parent: table, pose: {xyz: [-0.2, 0.35, 0.025], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.05]}}]}
    - {name: b4, parent: table, pose: {xyz: [0.2, 0.45, 0.035], rpy: [0, 0, -0.5]}, shapes: [{shape: {type: box, size: [0.04, 0.06, 0.07]}}]}
    - {name: b5, parent: table, pose: {xyz: [0.9, 0.35, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.06]}}]}
regions:
  goal: {surface: table, center: [0.45, 0.2], half: [0.06, 0.06]}
goal: {object: b1, region: goal}
