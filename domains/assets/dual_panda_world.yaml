# The default dual-arm table world (dvr world file, see geometry/world.h).
# Tabletop 2.3 x 1.24 m, top surface at z = 0.6, 0.1 m thick; two Pandas on the table top at
# (-0.4, -0.3) and (+0.4, -0.3), both turned +90 deg about z (x axes point across the table).
# A Panda reaches about 0.86 m from its shoulder, so the table ends (|x| > 1.0) are reachable by
# one arm only: box_right only by the right arm, box_left only by the left arm.
name: dual_panda_table
frames:
  - name: table
    parent: world
    pose: {xyz: [0, 0, 0.6]}          # frame on the top surface, z up
    shapes:
      - name: table_top
        pose: {xyz: [0, 0, -0.05]}
        shape: {type: box, size: [2.3, 1.24, 0.1]}
robots:
  - urdf: panda.urdf
    prefix: left_
    parent: table
    pose: {xyz: [-0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}
    home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]
  - urdf: panda.urdf
    prefix: right_
    parent: table
    pose: {xyz: [0.4, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}
    home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]
objects:
  - name: box_right
    parent: table
    pose: {xyz: [1.0, 0.15, 0.03]}
    shapes:
      - shape: {type: box, size: [0.06, 0.06, 0.06]}
  - name: box_left
    parent: table
    pose: {xyz: [-1.0, 0.15, 0.03], rpy: [0, 0, 0.5]}
    shapes:
      - shape: {type: box, size: [0.06, 0.06, 0.06]}
  - name: can
    parent: table
    pose: {xyz: [0.0, 0.25, 0.06]}
    shapes:
      - shape: {type: cylinder, radius: 0.03, height: 0.12}
