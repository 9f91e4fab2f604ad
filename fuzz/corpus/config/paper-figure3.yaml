name: paper-figure3
units:
  length: m
  angle: deg
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.3}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.3}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.3}}
fourier:
  band_limit: 10
  p_grid: {rule: paper_uniform, step: 0.2, count: 300}
methods:
  fourier: true
  brute_force: {samples_per_joint: 60}
  monte_carlo: {samples: 10000000, seed: 1}
grids:
  cartesian: {x: [-3.2, 3.2], y: [-3.2, 3.2], count: 160}
  polar: {r_max: 3.2, r_count: 200, phi_count: 360}
  orientation: {count: 180}
outputs:
  npy: true
  png: true
  report: true
