# A tabletop scene of posed shapes for `dvr render`: the five object kinds of the two domains
# (boxes, a cylinder, triangular and pentagonal prisms) and the hook tool as a compound.
raster:
  x: [-0.6, 0.6]
  y: [-0.4, 0.4]
  resolution: 128
  table_z: 0.0
  samples: 2
shapes:
  - name: box_a
    shape: {type: box, size: [0.10, 0.06, 0.08]}
    pose: {xyz: [-0.35, 0.15, 0.04], rpy: [0, 0, 0.4]}
  - name: box_b
    shape: {type: box, size: [0.05, 0.05, 0.12]}
    pose: {xyz: [0.30, -0.20, 0.06]}
  - name: can
    shape: {type: cylinder, radius: 0.035, height: 0.12}
    pose: {xyz: [0.0, 0.22, 0.06]}
  - name: triangle
    shape: {type: regular_prism, sides: 3, radius: 0.06, height: 0.05}
    pose: {xyz: [-0.10, -0.15, 0.025], rpy: [0, 0, 0.3]}
  - name: pentagon
    shape: {type: regular_prism, sides: 5, radius: 0.05, height: 0.05}
    pose: {xyz: [0.25, 0.12, 0.025]}
  - name: hook
    shape:
      type: compound
      parts:
        - name: handle
          shape: {type: box, size: [0.30, 0.02, 0.02]}
          pose: {xyz: [0.0, 0.0, 0.0]}
        - name: blade
          shape: {type: box, size: [0.02, 0.10, 0.02]}
          pose: {xyz: [0.14, 0.04, 0.0]}
    pose: {xyz: [-0.30, -0.25, 0.01]}
