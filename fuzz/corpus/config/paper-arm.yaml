name: paper-arm
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
fourier:
  band_limit: 40
  p_grid: {rule: gauss_legendre, p_max: 240, panels: 140, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 10000000, seed: 1}
grids:
  cartesian: {x: [-3.2, 3.2], y: [-3.2, 3.2], count: 160}
  orientation: {count: 180}
queries:
  eps: [0.25, 0.5, 1.0]
  delta: [10, 30]
  radii: [0.5, 0.9, 0.95, 0.99]
  hdr: [0.5, 0.9]
  hdr_grid: 401
