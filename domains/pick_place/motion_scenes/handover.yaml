# Handover (4 actions): the box is reachable only by the left arm, the goal only by the right arm.
# The left arm picks the box from the top, hands it to the right arm (side grasp below the left
# fingers, approaching from the right arm's side, mode 2: TCP z along -x of the box; the box is
# 20 cm high, so the side variant applies), the right arm places it on the goal square, and the left arm withdraws (a reach above its
# own side of the table). The withdrawal makes the handover a 4-action skeleton with a real
# hand-to-hand transfer; it also checks that the left gripper clears the box after the release.
name: handover
world:
  name: handover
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
      pose: {xyz: [-0.95, 0.1, 0.1]}
      shapes:
        - shape: {type: box, size: [0.05, 0.05, 0.2]}
regions:
  goal: {surface: table, center: [0.95, 0.1], half: [0.05, 0.05]}
actions:
  - {skill: grasp, robot: left, object: box, mode: 3}
  - {skill: handover, robot: right, object: box, mode: 2}
  - {skill: place, object: box, region: goal}
  - {skill: reach, robot: left, position: [-0.5, 0.0, 1.0]}
