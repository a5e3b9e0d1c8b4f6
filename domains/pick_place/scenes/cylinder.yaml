# A cylinder. b1 is a can (radius 3 cm, height 12 cm) in front of the right arm; the goal square is
# within the right arm's reach. Shortest solution, by hand: 2 actions,
#   (grasp right b1 mK) (place right b1 goal)
name: cylinder
domain: pick_place
world:
  name: cylinder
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
    - {name: b1, parent: table, pose: {xyz: [0.7, 0.05, 0.06]}, shapes: [{shape: {type: cylinder, radius: 0.03, height: 0.12}}]}
regions:
  goal: {surface: table, center: [0.45, 0.35], half: [0.06, 0.06]}
goal: {object: b1, region: goal}
