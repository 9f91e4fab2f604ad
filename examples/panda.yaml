# Franka Emika Panda, from Franka's published modified (Craig) DH table (Franka Control Interface
# documentation, "Robot and interface specifications"): a = (0, 0, 0, 0.0825, -0.0825, 0, 0.088),
# d = (0.333, 0, 0.316, 0, 0.384, 0, 0), alpha = (0, -90, 90, 90, -90, 90, 90) deg, flange
# d = 0.107 m (the tool). Large errors (3-10 deg per joint, several families), where the Gaussians
# break down; the orientation law comes exactly from SO(3) harmonic analysis.
#
#   kinerr run examples/panda.yaml --out out/panda
name: panda
units: {length: m, angle: deg}
chain:
  convention: modified
  q: [0, -45, 0, -135, 0, 90, 45]
  tool: {xyz: [0, 0, 0.107]}
  dh:
    - {a: 0, alpha: 0, d: 0.333, theta: 0, joint_error: {family: wrapped_normal, stddev: 4}}
    - {a: 0, alpha: -90, d: 0, theta: 0, joint_error: {family: von_mises, stddev: 5}}
    - {a: 0, alpha: 90, d: 0.316, theta: 0, joint_error: {family: uniform, width: 12}}
    - {a: 0.0825, alpha: 90, d: 0, theta: 0, joint_error: {family: wrapped_normal, stddev: 6, offset: 2}}
    - {a: -0.0825, alpha: -90, d: 0.384, theta: 0, joint_error: {family: wrapped_cauchy, scale: 2}}
    - {a: 0, alpha: 90, d: 0, theta: 0, joint_error: {family: von_mises, stddev: 8}}
    - {a: 0.088, alpha: 90, d: 0, theta: 0, joint_error: {family: wrapped_normal, stddev: 10}}
methods:
  monte_carlo: {samples: 1000000, seed: 5}
  gaussian: [first, second, fourth]
  so3_orientation: {band_limit: 48}
queries:
  - {eps: 0.05}
  - {eps: 0.1, delta: 20}
  - {eps: 0.2, delta: 40}
