name: workspace-10
units: {length: m, angle: deg}
chain:
  links:
    - {length: 0.1, range: [-30, 30]}
  repeat: 10
fourier:
  resolution: {tolerance: 1.0e-6}
methods:
  fourier: true
  monte_carlo: {samples: 2000000, seed: 1}
grids:
  polar: {r_max: 1.0, r_count: 100, phi_count: 180}
  cartesian: {x: [-0.4, 1.05], y: [-1.05, 1.05], x_count: 145, y_count: 210}
