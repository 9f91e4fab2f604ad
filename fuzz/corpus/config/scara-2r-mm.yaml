name: scara-2r-mm
units: {length: mm, angle: deg}
chain:
  links:
    - length: 325
      nominal_angle: 20
      joint_error: {family: uniform, width: 0.0333333333333333}   # 2 arc-minutes of play
      length_error: {family: normal, stddev: 0.025}
    - length: 275
      nominal_angle: 70
      joint_error: {family: uniform, width: 0.0333333333333333}
      length_error: {family: normal, stddev: 0.025}
fourier:
  frame: tool
  band_limit: 50
  p_grid: {rule: gauss_legendre, p_max: 120, panels: 10, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 10000000, seed: 2024}
grids:
  cartesian: {x: [305.05, 305.75], y: [385.80, 386.50], count: 140}
  orientation: {count: 120, range: [89.94, 90.06]}
queries:
  eps: [0.05, 0.1, 0.15]
  delta: [0.0166666666666667, 0.025]   # 1 and 1.5 arc-minutes
  radii: [0.5, 0.9, 0.95, 0.99]
  hdr: [0.5, 0.9, 0.99]
  hdr_grid: 161
