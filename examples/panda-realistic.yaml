# Franka Emika Panda (Franka's published modified-DH table, as in panda.yaml) with realistic
# errors: harmonic-drive lost motion of about 1 arcmin (uniform, width 1/60 deg) on every joint
# but the first, whose encoder noise (0.005 deg) carries a calibration offset; calibration
# offsets of 0.01-0.1 deg on joints 2-4, and link tolerances of 0.05 mm (1 sigma) in each
# direction on the first four links.
#
# The angle errors (~0.05 deg) are far below what an SO(3) series of band limit <= 256 resolves
# (it needs L ~ 3 / sigma), so this regime uses Monte Carlo and the Gaussians; panda.yaml adds the
# SO(3) path at 3-10 deg.
#
# The calibration offsets move the tool point by about a millimetre, more than the noise
# spreads it: the queries about the nominal point show that.
#
#   kinerr run examples/panda-realistic.yaml --out out/panda-realistic
name: panda-realistic
units: {length: m, angle: deg}
chain:
  convention: modified
  q: [0, -45, 0, -135, 0, 90, 45]
  tool: {xyz: [0, 0, 0.107]}
  dh:
    - {a: 0, alpha: 0, d: 0.333, theta: 0,
       joint_error: {family: wrapped_normal, stddev: 0.005, offset: 0.02}, link_error: &link
         {covariance: [[2.5e-9, 0, 0, 0, 0, 0], [0, 2.5e-9, 0, 0, 0, 0], [0, 0, 2.5e-9, 0, 0, 0],
                       [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0]]}}
    - {a: 0, alpha: -90, d: 0, theta: 0,
       joint_error: {family: uniform, width: 0.0167, offset: -0.1}, link_error: *link}
    - {a: 0, alpha: 90, d: 0.316, theta: 0,
       joint_error: {family: uniform, width: 0.0167, offset: 0.05}, link_error: *link}
    - {a: 0.0825, alpha: 90, d: 0, theta: 0,
       joint_error: {family: uniform, width: 0.0167, offset: 0.01}, link_error: *link}
    - {a: -0.0825, alpha: -90, d: 0.384, theta: 0, joint_error: {family: uniform, width: 0.0167}}
    - {a: 0, alpha: 90, d: 0, theta: 0, joint_error: {family: uniform, width: 0.0167}}
    - {a: 0.088, alpha: 90, d: 0, theta: 0, joint_error: {family: uniform, width: 0.0167}}
methods:
  monte_carlo: {samples: 1000000, seed: 21}
  gaussian: [first, second, fourth]
queries:
  - {eps: 0.0009}
  - {eps: 0.0011}
  - {eps: 0.0015, delta: 0.14}
