# The paper's arm (Wang & Chirikjian, section 4): three unit links at 30 degrees, wrapped-normal
# backlash in the paper's eq. 9 convention with sigma^2 = 0.1, with tolerance queries about the
# nominal tool point (1.366, 2.366) and a Monte Carlo check of every answer.
#
# Resolution for queries to Monte Carlo precision (1e-4), finer than the paper's figure:
#   M = 40: the joint errors are large (c_n = e^{-0.1 n^2} < 1e-17 for n > 20), so the rows die out
#          long before the band edge and M does not have to grow with p_max;
#   p_max = 240, 140 panels of 10 Gauss points (width 1.7 <= 10 / 5.7: the largest distance from
#          the target, 2.73 + 3, that the disc and window integrals see);
#   hdr: 50 and 90 % only. The density jumps at the workspace boundary r = 3 and the 99 %
#          region's edge runs along it: Gibbs ringing there keeps that region's mass ~1e-3 off at
#          any affordable p_max (see docs/conventions.md, "Queries").
#
#   kinerr run examples/paper-arm.yaml --out out/paper-arm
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
