# Handover with an occupied goal. As in handover.yaml, b1 (5 x 5 x 20 cm) is within reach of the
# left arm only and the goal of the right arm only; b2 (6.5 x 6.5 x 6 cm) sits on the goal square
# (half size 4 cm, so b1 cannot be placed beside it while b2 stays at the centre; a placement only
# needs the origin inside the region, so b2 may also move to the goal's edge). Shortest solution,
# by hand: 5 actions,
#   (grasp right b2 mK) (place right b2 table) (grasp left b1 mL) (grasp right b1 mM)
#   (place right b1 goal)
# (the blocking box must leave the goal, which only the right arm reaches, and the right arm must
# be free again before it takes b1 from the left arm; the left arm cannot hold b2 for it because
# it must be free to pick b1 and no place of b2 by the left arm is shorter). Length <= 4 fails:
# 3 actions are needed for the handover and placement alone, and the right arm must grasp and
# release b2 (2 more) before its handover grasp.
name: handover_occupied
domain: pick_place
world:
  name: handover_occupied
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
    - {name: b1, parent: table, pose: {xyz: [-0.95, 0.1, 0.1], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.2]}}]}
    - {name: b2, parent: table, pose: {xyz: [0.95, 0.1, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.065, 0.065, 0.06]}}]}
regions:
  goal: {surface: table, center: [0.95, 0.1], half: [0.04, 0.04]}
goal: {object: b1, region: goal}
