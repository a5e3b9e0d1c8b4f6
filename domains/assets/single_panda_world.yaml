# One Panda at the middle of the long edge of the same table (dvr world file, see geometry/world.h).
name: single_panda_table
frames:
  - name: table
    parent: world
    pose: {xyz: [0, 0, 0.6]}
    shapes:
      - name: table_top
        pose: {xyz: [0, 0, -0.05]}
        shape: {type: box, size: [2.3, 1.24, 0.1]}
robots:
  - urdf: panda.urdf
    prefix: ""
    parent: table
    pose: {xyz: [0, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}
    home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]
objects:
  - name: box
    parent: table
    joint: planar
    pose: {xyz: [0.3, 0.2, 0.03]}
    shapes:
      - shape: {type: box, size: [0.06, 0.06, 0.06]}
