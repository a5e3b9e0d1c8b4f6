# Handover of a flat, elongated box. b1 (24 x 5 x 4 cm, its long side along x) lies at the far
# left end of the table, within reach of the left arm only; the goal square is at the far right
# end, within reach of the right arm only. At 4 cm b1 is too low for a side-grasp handover (the
# taker's palm would end in the table when it sets the box down), so the handover is the top-top
# variant: both hands grasp from the top, closing across the 5 cm side (modes 3 and 4; modes 1 and
# 2 would close across the 24 cm side, wider than the gripper opens), at least 8.8 cm apart along
# the box. Shortest solution, by hand: 3 actions,
#   (grasp left b1 mK) (grasp right b1 mL) (place right b1 goal)    K, L in {3, 4}
# where the second grasp is a handover (the left arm holds b1). No 2-action sequence works: the
# arm that grasps b1 from the table must be the left one, and it cannot reach the goal.
name: handover_flat
domain: pick_place
world:
  name: handover_flat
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
    - {name: b1, parent: table, pose: {xyz: [-0.95, 0.1, 0.02], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.24, 0.05, 0.04]}}]}
regions:
  goal: {surface: table, center: [0.95, 0.1], half: [0.05, 0.05]}
goal: {object: b1, region: goal}
