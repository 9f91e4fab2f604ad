# A seven-axis arm from a URDF file (examples/arm7.urdf, written here from the published DH table
# of the KUKA LBR iiwa 7 R800), per-joint errors by joint name; errors of 2-4 deg (worn joints),
# with the orientation law from SO(3) harmonic analysis.
#
#   kinerr run examples/arm7-urdf.yaml --out out/arm7
name: arm7
units: {length: m, angle: deg}
chain:
  urdf: arm7.urdf
  base_link: link0
  tip_link: flange
  q: {joint1: 20, joint2: 45, joint3: -10, joint4: -80, joint5: 15, joint6: 60, joint7: 30}
  joint_errors:
    joint1: {family: wrapped_normal, stddev: 2}
    joint2: {family: wrapped_normal, stddev: 3, offset: 0.5}
    joint3: {family: von_mises, stddev: 2}
    joint4: {family: uniform, width: 6}
    joint5: {family: wrapped_normal, stddev: 3}
    joint6: {family: von_mises, stddev: 2.5}
    joint7: {family: wrapped_normal, stddev: 4}
methods:
  monte_carlo: {samples: 1000000, seed: 13}
  gaussian: [first, second, fourth]
  so3_orientation: {band_limit: 64}
queries:
  - {eps: 0.02}
  - {eps: 0.04, delta: 6}
  - {eps: 0.08, delta: 12}
