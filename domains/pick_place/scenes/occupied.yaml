# Goal occupied. b2 (6.5 x 6.5 x 6 cm) sits on the goal square, whose half size is 4 cm: b1's
# origin must lie within 4 cm of the centre, where it would overlap b2 (their footprints need
# (6.5 + 5) / 2 = 5.75 cm between centres), so b2 must leave the square first. Both arms reach b2
# and the goal. Shortest solution, by hand: 3 actions, one arm keeps b2 lifted away while the
# other places b1:
#   (grasp A b2 mK) (grasp B b1 mL) (place B b1 goal)    A != B
# 2 actions cannot succeed (the only 2-action sequences reaching the goal place b1 with b2 still
# on the square). Without the lifting trick it is 4: grasp b2, place b2 table, grasp b1, place b1.
name: occupied
domain: pick_place
world:
  name: occupied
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
    - {name: b1, parent: table, pose: {xyz: [0.2, 0.35, 0.04], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.05, 0.05, 0.08]}}]}
    - {name: b2, parent: table, pose: {xyz: [0.0, 0.2, 0.03], rpy: [0, 0, 0]}, shapes: [{shape: {type: box, size: [0.065, 0.065, 0.06]}}]}
regions:
  goal: {surface: table, center: [0.0, 0.2], half: [0.04, 0.04]}
goal: {object: b1, region: goal}
