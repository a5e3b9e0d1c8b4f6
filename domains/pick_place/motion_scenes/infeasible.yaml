# A box out of both arms' reach (far corner of the table): every bound level says infeasible.
name: infeasible
world:
  name: infeasible
  frames:
    - name: table
      parent: world
      pose: {xyz: [0, 0, 0.6]}
      shapes:
        - name: table_top
          pose: {xyz: [0, 0, -0.05]}
          shape: {type: box, size: [2.3, 1.24, 0.1]}
  robots:
    - urdf: "dvr:panda.urdf"
      prefix: left_
      parent: table
      pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}
      home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]
    - urdf: "dvr:panda.urdf"
      prefix: right_
      parent: table
      pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}
      home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]
  objects:
    - name: box
      parent: table
      pose: {xyz: [0.0, 0.58, 0.03]}
      shapes:
        - shape: {type: box, size: [0.05, 0.05, 0.06]}
regions:
  goal: {surface: table, center: [0.3, 0.1], half: [0.06, 0.06]}
actions:
  - {skill: grasp, robot: right, object: box, mode: 1}
  - {skill: place, object: box, region: goal}
