# Workspace density of a planar 10-link arm (Wang & Chirikjian 2004): every joint ranges
# uniformly over [-30, 30] deg (a joint range is a uniform joint error of the range's width around
# its midpoint). Fourier propagation with the resolution chosen from the chain, against Monte Carlo.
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
