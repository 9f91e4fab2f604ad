# Tolerance allocation for the paper's arm (three unit links, wrapped-normal joints in the paper's
# eq. 9 convention) over a 100-pose sweep: the cheapest joint standard deviations that keep the
# tool within 1 m of its nominal point with probability 99.73 % at every pose, the elbow and the
# wrist bent between 40 and 140 deg. A joint costs coefficient / stddev (deg): the base joint 3,
# the elbow 2, the wrist 1. The certificate draws 200 000 arms at each binding pose.
#
#   kinerr allocate examples/allocate-paper-arm.yaml --out out/allocate
#
# Resolution, chosen for spreads >= 5 deg (0.087 rad: c_n negligible beyond n ~ 100): M = 100;
# p_max = 60 with 60 panels of 10 Gauss points (width 1 <= order / distance for targets within
# 3 m). At 5 and 8 deg the disc probabilities agree with Monte Carlo (2e6 draws) to 0.2-0.9 SE.
# The bounds reach down to 3 deg so that the worst-case stack-up has an allocation (3.5 deg);
# its Fourier P is then off by ~1e-6 (it prints 1.000001), its Monte Carlo P is 1.
# The sweep keeps the arm bent: near the straight pose the density has an edge at the
# workspace boundary r = 3 and the disc integral converges slowly in p (docs/allocation.md).
name: allocate-paper-arm
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1.0, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
fourier:
  band_limit: 100
  p_grid: {rule: gauss_legendre, p_max: 60, panels: 60, order: 10}
methods:
  fourier: true
sweep:
  grid: [[30, 30, 1], [40, 140, 10], [40, 140, 10]]
allocate:
  requirement: {eps: 1.0, probability: 0.9973}
  margin: 0.0005
  variables:
    - {joint: 1, bounds: [3, 30], cost: {coefficient: 3, exponent: 1}}
    - {joint: 2, bounds: [3, 30], cost: {coefficient: 2, exponent: 1}}
    - {joint: 3, bounds: [3, 30], cost: {coefficient: 1, exponent: 1}}
  certificate: {samples: 200000, seed: 7}
