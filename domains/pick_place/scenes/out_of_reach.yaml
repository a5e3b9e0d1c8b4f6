# Out of reach. b1 (5 x 5 x 6 cm) lies at the far right corner of the table, (1.1, 0.55) in table
# coordinates: 1.12 m from the right arm's shoulder (base (0.4, -0.3), shoulder 0.333 m above it)
# and 1.73 m from the left one, beyond the Panda's 0.855 m reach. No solution at any length.
name: out_of_reach
domain: pick_place
world:
  name: out_of_reach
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
    - {name: b1, parent: table, pose: {xyz: [1.1, 0.55, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.06]}}]}
regions:
  goal: {surface: table, center: [0.45, 0.35], half: [0.06, 0.06]}
goal: {object: b1, region: goal}
