name: five-link-mixed
units: {length: m, angle: deg}
chain:
  base: {x: 0.1, y: 0.05, theta: 10}
  tool: {x: 0.05, y: 0.0, theta: 0}
  links:
    - {length: 0.40, nominal_angle: 20, joint_error: {family: von_mises, stddev: 4}}
    - {length: 0.35, nominal_angle: 110, joint_error: {family: wrapped_cauchy, scale: 6}}
    - {length: 0.30, nominal_angle: 100, joint_error: {family: uniform, width: 15}}
    - length: 0.20
      nominal_angle: -120
      joint_error:
        family: mixture
        components:
          - {weight: 0.8, family: wrapped_normal, stddev: 3}
          - {weight: 0.2, family: uniform, width: 10, offset: 6}
    - length: 0.15
      nominal_angle: 90
      joint_error:
        family: empirical
        samples: [0.05, -0.32, 0.48, -1.85, 0.64, -0.09, -0.57, 0.42, -2.04, 0.11, -0.58, 0.79, 0.83,
                  -0.81, -0.82, -1.46, -0.65, 0.68, 1.33, 0.57, 0.34, -0.74, 0.53, -0.68, 0.59, 0.06,
                  1.33, 0.54, 1.94, -0.19, 1.21, 0.57, 2.34, -2.05, 1.35, -0.93, -0.74, 0.28, -1.51,
                  -1.13, -0.31, -0.09, -1.98, -0.75, 0.12, 2.39, 1.97, 2.50, 2.09, 3.44, 1.85, 2.55,
                  2.11, 3.18, 1.72, 3.20, 1.54, 1.41, 2.06, 2.57]
fourier:
  band_limit: 280
  p_grid: {rule: gauss_legendre, p_max: 200, panels: 45, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 10000000, seed: 5}
grids:
  cartesian: {x: [-0.6, 0.1], y: [-0.05, 0.65], count: 140}
  orientation: {count: 180, range: [170, 250]}
queries:
  eps: [0.02, 0.05, 0.1]
  delta: [2, 5]
  radii: [0.5, 0.9, 0.95, 0.99]
  hdr: [0.5, 0.9]
  hdr_grid: 301
