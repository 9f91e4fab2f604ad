# The UR5 of ur5.yaml (Universal Robots' published DH table) with large joint errors, 5-10 deg
# (worn or badly calibrated joints), where the Gaussians lose the shape of the position density.
# The orientation law comes exactly from SO(3) harmonic analysis (band limit 48).
#
#   kinerr run examples/ur5-large.yaml --out out/ur5-large
name: ur5-large
units: {length: m, angle: deg}
chain:
  convention: standard
  q: [30, -60, 80, -110, -90, 15]
  dh:
    - {a: 0, alpha: 90, d: 0.089159, theta: 0, joint_error: {family: wrapped_normal, stddev: 5}}
    - {a: -0.425, alpha: 0, d: 0, theta: 0, joint_error: {family: wrapped_normal, stddev: 5}}
    - {a: -0.39225, alpha: 0, d: 0, theta: 0, joint_error: {family: von_mises, stddev: 8}}
    - {a: 0, alpha: 90, d: 0.10915, theta: 0, joint_error: {family: uniform, width: 20}}
    - {a: 0, alpha: -90, d: 0.09465, theta: 0, joint_error: {family: wrapped_cauchy, scale: 3}}
    - {a: 0, alpha: 0, d: 0.0823, theta: 0, joint_error: {family: wrapped_normal, stddev: 10}}
methods:
  monte_carlo: {samples: 1000000, seed: 11}
  gaussian: [first, second, fourth]
  so3_orientation: {band_limit: 48, axis_map: true}
queries:
  - {eps: 0.05}
  - {eps: 0.1}
  - {eps: 0.1, delta: 15}
  - {eps: 0.2, delta: 30}
