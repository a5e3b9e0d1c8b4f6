# Too wide to grasp. b1 is 9 x 9 x 6 cm: wider than the gripper's 7 cm grasp in both horizontal
# directions, so no grasp mode (top grasp or handover) applies. No solution at any length.
name: too_wide
domain: pick_place
world:
  name: too_wide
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
    - {name: b1, parent: table, pose: {xyz: [0.6, 0.1, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.09, 0.09, 0.06]}}]}
regions:
  goal: {surface: table, center: [0.45, 0.35], half: [0.06, 0.06]}
goal: {object: b1, region: goal}
