# A SCARA-like 2R arm in millimetres: links of 325 and 275 mm, 2 arc-minutes of play (uniform
# backlash) in each joint, and a normal length tolerance of 25 um on each link.
#
# The errors are small: the tool point spreads over about +-0.2 mm, 1/3000 of the reach. In the
# base frame the Fourier method would need a band limit M ~ p_max * reach ~ 120/mm * 600 mm =
# 72000. In the tool frame (fourier.frame: tool, docs/conventions.md "Tool-frame factors") the
# error g_nom^-1 g lives near the identity, and M only has to cover p_max times the spread:
#   p_max = 120/mm  ~ 6 / (25 um, the sharpest feature: the length tolerance blurring the edges
#                     of the parallelogram the two uniform joints sweep),
#   M     = 50      > p_max * 0.3 mm (support of the error about the nominal tool point),
#   11 panels of width 10.9/mm <= 10 Gauss points / (0.7 mm: support + the largest eps), with the
#   margin the resolution assessment asks for.
#
#   kinerr run examples/scara-2r-mm.yaml --out out/scara
name: scara-2r-mm
units: {length: mm, angle: deg}
chain:
  links:
    - length: 325
      nominal_angle: 20
      joint_error: {family: uniform, width: 0.0333333333333333}   # 2 arc-minutes of play
      length_error: {family: normal, stddev: 0.025}
    - length: 275
      nominal_angle: 70
      joint_error: {family: uniform, width: 0.0333333333333333}
      length_error: {family: normal, stddev: 0.025}
fourier:
  frame: tool
  band_limit: 50
  p_grid: {rule: gauss_legendre, p_max: 120, panels: 11, order: 10}
methods:
  fourier: true
  monte_carlo: {samples: 10000000, seed: 2024}
grids:
  cartesian: {x: [305.05, 305.75], y: [385.80, 386.50], count: 140}
  orientation: {count: 120, range: [89.94, 90.06]}
queries:
  eps: [0.05, 0.1, 0.15]
  delta: [0.0166666666666667, 0.025]   # 1 and 1.5 arc-minutes
  radii: [0.5, 0.9, 0.95, 0.99]
  hdr: [0.5, 0.9, 0.99]
  hdr_grid: 161
