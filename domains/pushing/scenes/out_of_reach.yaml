# A 3.6 m table; the goal lies near its far end, 1.73 m from the arm's shoulder: farther than the
# arm (1.02 m from the shoulder to the TCP), the hook (0.39 m from the grip to the far end of its
# blade) and the box (8.5 cm bounding radius) reach together (1.50 m), so no push can leave the
# box there: no solution.
name: out_of_reach
domain: pushing
world:
  name: out_of_reach
  frames:
    - {name: table, parent: world, pose: {xyz: [0, 0, 0.6]}, shapes: [{name: table_top, pose: {xyz: [0, 0, -0.05]}, shape: {type: box, size: [3.6, 1.24, 0.1]}}]}
  robots:
    - {urdf: "dvr:panda.urdf", prefix: "", parent: table, pose: {xyz: [0, -0.3, 0], rpy: [0, 0, 1.5707963267948966]}, home: [0, -0.5, 0, -2, 0, 2, -0.5, 0.04]}
  objects:
    # The hook: a 36 cm shaft along the tool frame's y axis from its origin (the grip end) and a
    # 14 cm blade across its far end; both 3 x 3 cm in section, lying on the table.
    - {name: hook, parent: table, pose: {xyz: [0.3, -0.05, 0.015]}}
    - {name: hook_shaft, parent: hook, pose: {xyz: [0, 0.18, 0]}, shapes: [{shape: {type: box, size: [0.03, 0.36, 0.03]}}]}
    - {name: hook_blade, parent: hook, pose: {xyz: [0.055, 0.345, 0]}, shapes: [{shape: {type: box, size: [0.14, 0.03, 0.03]}}]}
    - {name: box, parent: table, pose: {xyz: [-0.1, 0.3, 0.04]}, shapes: [{shape: {type: box, size: [0.12, 0.12, 0.08]}}]}
tool: hook
goal: {object: box, pose: [-1.6, 0.3, 0]}
