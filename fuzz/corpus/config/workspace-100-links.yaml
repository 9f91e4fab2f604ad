name: workspace-100
units: {length: m, angle: deg}
chain:
  links:
    - {length: 0.01, range: [-10, 10]}
  repeat: 100
fourier:
  resolution: {tolerance: 1.0e-6}
methods:
  fourier: true
  monte_carlo: {samples: 1000000, seed: 1}
grids:
  cartesian: {x: [-0.4, 1.05], y: [-1.05, 1.05], x_count: 145, y_count: 210}
