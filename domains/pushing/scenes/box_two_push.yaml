# Two pushes bring the box to the goal. The box (12 x 12 x 8 cm) lies at y = 15 cm on the table
# (box_one_push: 30 cm); its goal is 35 cm farther away along +y, same yaw.
# Shortest solution, by hand: 4 actions, (grasp hook) (push PART box box_f4) (push PART box box_f4)
# (final box). No sequence of 3 actions reaches the goal: a push's contact lasts the second half
# of its phase, 6 slices of 0.1 s, and the object's speed is at most 0.5 m/s along each table
# axis (physics max_speed), so one push moves the box by at most 30 cm along y.
name: box_two_push
domain: pushing
world:
  name: box_two_push
  frames:
    - {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [2.3, 1.24, 0.1]}}]}
  robots:
    - {urdf: "dvr:panda.urdf", prefix: "", parent: table, pose: {xyz: [0, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    # The hook: a 36 cm shaft along the tool frame's y axis from its origin (the grip end) and a
    # 14 cm blade across its far end; both 3 x 3 cm in section, lying on the table.
    - {name: hook, parent: table, pose: {xyz: [0.3, -0.05, 0.015]}}
    - {name: hook_shaft, parent: hook, pose: {xyz: [0, 0.18, 0]}, shapes: [{shape: {type: box, size: [0.03, 0.36, 0.03]}}]}
    - {name: hook_blade, parent: hook, pose: {xyz: [0.055, 0.345, 0]}, shapes: [{shape: {type: box, size: [0.14, 0.03, 0.03]}}]}
    - {name: box, parent: table, pose: {xyz: [-0.1, 0.15, 0.04]}, shapes: [{shape: {type: box, size: [0.12, 0.12, 0.08]}}]}
tool: hook
goal: {object: box, pose: [-0.1, 0.5, 0]}
