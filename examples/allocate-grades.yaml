# Tolerance allocation from grade tables: the paper's arm geometry at one pose (30, 60, 60 deg),
# wrapped-normal joints and a uniform length tolerance on the first link, each bought from a
# table of grades (spread, price). The requirement: the tool within 0.75 m of its nominal point
# with probability 99 %. The search visits the 192 combinations in order of price and stops at
# the first that meets the requirement (combinations looser than one that failed are skipped).
#
#   kinerr allocate examples/allocate-grades.yaml --out out/allocate-grades
#
# Resolution: the tightest grade, 5 deg, needs M ~ 8.6 / 0.087 = 100; p_max = 60, 60 panels.
name: allocate-grades
units: {length: m, angle: deg}
chain:
  links:
    - length: 1.0
      nominal_angle: 30
      joint_error: {family: wrapped_normal, stddev: 6}
      length_error: {family: uniform, width: 0.1}
    - {length: 1.0, nominal_angle: 60, joint_error: {family: wrapped_normal, stddev: 6}}
    - {length: 1.0, nominal_angle: 60, joint_error: {family: wrapped_normal, stddev: 6}}
fourier:
  band_limit: 100
  p_grid: {rule: gauss_legendre, p_max: 60, panels: 60, order: 10}
methods:
  fourier: true
allocate:
  requirement: {eps: 0.75, probability: 0.99}
  margin: 0.001
  variables:
    - {joint: 1, grades: [[5, 40], [6, 28], [8, 14], [10, 9]]}
    - {joint: 2, grades: [[5, 30], [6, 21], [8, 10], [10, 7]]}
    - {joint: 3, grades: [[5, 20], [6, 14], [8, 7], [10, 5]]}
    - {link: 1, grades: [[0.05, 12], [0.1, 8], [0.2, 5]]}
  certificate: {samples: 400000, seed: 11}
