# Pick a cylinder (a can) with the right arm from the top and place it upright on a goal square;
# the same task as pick_place.yaml with a round object (grasp mode 3: fingers closing along y).
name: cylinder
world:
  name: cylinder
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
    - name: can
      parent: table
      pose: {xyz: [0.7, 0.1, 0.05]}
      shapes:
        - shape: {type: cylinder, radius: 0.03, height: 0.1}
regions:
  goal: {surface: table, center: [0.35, 0.3], half: [0.06, 0.06]}
actions:
  - {skill: grasp, robot: right, object: can, mode: 3}
  - {skill: place, object: can, region: goal}
