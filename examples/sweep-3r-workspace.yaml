# Accuracy over the workspace of a 3R planar arm (unit links, wrapped-normal joints, paper eq. 9
# convention with sigma^2 = 0.05): the first joint is held at 0 deg (a base rotation only turns
# the picture), the elbow and the wrist sweep [-150, 150] deg on an 11 x 11 grid. Each pose's
# queries are about its own nominal tool point; the picture colours the tool points by
# P(|x - x0| < 0.5) and rings the worst pose.
#
#   kinerr sweep examples/sweep-3r-workspace.yaml --out out/sweep
#   kinerr sweep examples/sweep-3r-workspace.yaml --shard 3/8 --out out/sweep   # one shard
#   kinerr merge examples/sweep-3r-workspace.yaml --shards 8 --out out/sweep    # join them
#
# Resolution: c_n = exp(-0.05 n^2) < 1e-16 for n > 27, so M = 30; p_max = 120 with 80 panels of
# 10 Gauss points integrates distances out to the farthest target plus the arm's reach without a
# resolution warning; the answers agree with 60 x 8 and 120 x 8 to 1e-14 and with Monte Carlo
# (tests/test_sweep.cpp, at four poses).
name: sweep-3r
units: {length: m, angle: deg}
chain:
  links:
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
    - {length: 1.0, nominal_angle: 0, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.05}}
fourier:
  band_limit: 30
  p_grid: {rule: gauss_legendre, p_max: 120, panels: 80, order: 10}
methods:
  fourier: true
grids:
  orientation: {count: 8}
queries:
  eps: [0.25, 0.5]
  radii: [0.5, 0.99]
  hdr: []
sweep:
  grid: [[0, 0, 1], [-150, 150, 11], [-150, 150, 11]]
  picture: {eps: 0.5}
