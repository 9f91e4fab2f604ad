# Universal Robots UR5, from Universal Robots' published (standard) DH table ("Parameters for
# calculations of kinematics and dynamics", universal-robots.com): d1 = 0.089159, a2 = -0.425,
# a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m, alpha = (90, 0, 0, 90, -90, 0) deg.
# Realistic errors: harmonic-drive lost motion of about 1 arcmin (uniform, width 1/60 deg) on the
# wrist, encoder noise with calibration offsets of 0.01-0.05 deg on the large axes, and link
# tolerances of 0.05 mm (1 sigma) in each direction.
#
# The angle errors (~0.05 deg) are far below what an SO(3) series of band limit <= 256 resolves
# (it needs L ~ 3 / sigma), so this regime uses Monte Carlo and the Gaussians; ur5-large.yaml
# adds the SO(3) path.
#
#   kinerr run examples/ur5.yaml --out out/ur5
name: ur5
units: {length: m, angle: deg}
chain:
  convention: standard
  q: [30, -60, 80, -110, -90, 15]
  dh:
    - {a: 0, alpha: 90, d: 0.089159, theta: 0,
       joint_error: {family: wrapped_normal, stddev: 0.01, offset: 0.02}, link_error: &link
         {covariance: [[2.5e-9, 0, 0, 0, 0, 0], [0, 2.5e-9, 0, 0, 0, 0], [0, 0, 2.5e-9, 0, 0, 0],
                       [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]}}
    - {a: -0.425, alpha: 0, d: 0, theta: 0,
       joint_error: {family: wrapped_normal, stddev: 0.01, offset: -0.05}, link_error: *link}
    - {a: -0.39225, alpha: 0, d: 0, theta: 0,
       joint_error: {family: wrapped_normal, stddev: 0.01, offset: 0.03}, link_error: *link}
    - {a: 0, alpha: 90, d: 0.10915, theta: 0, joint_error: {family: uniform, width: 0.0167}}
    - {a: 0, alpha: -90, d: 0.09465, theta: 0, joint_error: {family: uniform, width: 0.0167}}
    - {a: 0, alpha: 0, d: 0.0823, theta: 0,
       joint_error: {family: von_mises, stddev: 0.01, offset: 0.01}}
methods:
  monte_carlo: {samples: 1000000, seed: 7}
  gaussian: [first, second, fourth]
queries:
  - {eps: 0.0005}
  - {eps: 0.001}
  - {eps: 0.001, delta: 0.06}
