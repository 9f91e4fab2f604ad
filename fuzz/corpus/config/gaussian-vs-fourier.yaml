name: gaussian-vs-fourier
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal, stddev: 10}}
  repeat: 3
fourier:
  band_limit: 60
  p_grid: {rule: gauss_legendre, p_max: 60, panels: 12, order: 20}
methods:
  fourier: true
  gaussian_first_order: true
  gaussian_second_order: true
  monte_carlo: {samples: 4000000, seed: 1}
grids:
  cartesian: {x: [-0.2, 2.8], y: [0.6, 3.6], count: 150}
  orientation: {count: 180}
