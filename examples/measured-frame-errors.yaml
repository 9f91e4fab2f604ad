# A three-link arm in millimetres whose second link ends in a flange with a measured frame error:
# 40 measured offsets (x, y, theta) of the flange frame in examples/data/flange-frame-errors.csv,
# lightly smoothed (5 um, 0.002 deg). Joints with 1 arc-minute wrapped-normal error, a uniform
# length tolerance of +-10 um on link 1, a tool offset of 50 mm.
#
# Small errors: the tool frame (fourier.frame: tool). The arm is folded so that the joints push
# the tool point in different directions: it spreads ~0.09 mm in every direction.
#   p_max = 100/mm ~ 8 / 0.08 mm (the narrowest direction),
#   M = 60 > p_max * 0.5 mm (where the error density still has mass),
#   16 p panels of 10 points: width 6.25/mm, what the resolution assessment asks for the grid
#   corners (8 panels resolve the queries, 0.8 mm, but not the whole cartesian grid).
#
#   kinerr run examples/measured-frame-errors.yaml --out out/flange
name: measured-frame-errors
units: {length: mm, angle: deg}
chain:
  tool: {x: 50}
  links:
    - length: 400
      nominal_angle: 30
      joint_error: {family: wrapped_normal, stddev: 0.0166666666666667}
      length_error: {family: uniform, width: 0.02}
    - length: 300
      nominal_angle: 100
      joint_error: {family: wrapped_normal, stddev: 0.0166666666666667}
      end_frame_error:
        file: data/flange-frame-errors.csv
        smoothing: {position: 0.005, angle: 0.002}
    - length: 150
      nominal_angle: 110
      joint_error: {family: wrapped_normal, stddev: 0.0166666666666667}
fourier:
  frame: tool
  band_limit: 60
  p_grid: {rule: gauss_legendre, p_max: 100, panels: 16, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 10000000, seed: 11}
grids:
  cartesian: {x: [53.1, 54.1], y: [256.1, 257.1], count: 160}
  orientation: {count: 120, range: [-120.1, -119.9]}
queries:
  eps: [0.05, 0.1, 0.2]
  delta: [0.02, 0.05]
  radii: [0.5, 0.9, 0.95, 0.99]
  hdr: [0.5, 0.9, 0.99]
  hdr_grid: 201
