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
        file: frames.csv
        smoothing: {position: 0.005, angle: 0.002}
    - length: 150
      nominal_angle: 110
      joint_error: {family: wrapped_normal, stddev: 0.0166666666666667}
fourier:
  frame: tool
  band_limit: 60
  p_grid: {rule: gauss_legendre, p_max: 100, panels: 8, order: 10}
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
