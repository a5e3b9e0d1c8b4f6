# A pentagonal prism (circumradius 7 cm, 8 cm high; 12.7 cm across at its narrowest) pushed
# 10 cm away from the arm, same yaw. Shortest solution, by hand: 3 actions, (grasp hook)
# (push PART pentagon pentagon_fK) (final pentagon).
name: pentagon_one_push
domain: pushing
world:
  name: pentagon_one_push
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
    - {name: pentagon, parent: table, pose: {xyz: [-0.1, 0.3, 0.04]}, shapes: [{shape: {type: regular_prism, sides: 5, radius: 0.07, height: 0.08}}]}
tool: hook
goal: {object: pentagon, pose: [-0.1, 0.4, 0]}
