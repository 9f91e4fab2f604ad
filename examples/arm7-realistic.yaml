# The seven-axis arm of arm7-urdf.yaml (examples/arm7.urdf, written here from the published DH
# table of the KUKA LBR iiwa 7 R800) with realistic joint errors by joint name: harmonic-drive
# lost motion of about 1 arcmin (uniform, width 1/60 deg), encoder noise of 0.005 deg on the
# first two axes and calibration offsets of 0.01-0.1 deg. (URDF chains take joint errors only;
# link tolerances need a DH or PoE description.)
#
# The angle errors are below what an SO(3) series resolves (L ~ 3 / sigma), so this regime uses
# Monte Carlo and the Gaussians; arm7-urdf.yaml adds the SO(3) path at 2-4 deg.
#
# The calibration offsets move the tool point by about a millimetre, more than the noise
# spreads it: the queries about the nominal point show that.
#
#   kinerr run examples/arm7-realistic.yaml --out out/arm7-realistic
name: arm7-realistic
units: {length: m, angle: deg}
chain:
  urdf: arm7.urdf
  base_link: link0
  tip_link: flange
  q: {joint1: 20, joint2: 45, joint3: -10, joint4: -80, joint5: 15, joint6: 60, joint7: 30}
  joint_errors:
    joint1: {family: wrapped_normal, stddev: 0.005, offset: 0.03}
    joint2: {family: wrapped_normal, stddev: 0.005, offset: -0.1}
    joint3: {family: uniform, width: 0.0167, offset: 0.02}
    joint4: {family: uniform, width: 0.0167, offset: 0.05}
    joint5: {family: uniform, width: 0.0167}
    joint6: {family: uniform, width: 0.0167, offset: 0.01}
    joint7: {family: uniform, width: 0.0167}
methods:
  monte_carlo: {samples: 1000000, seed: 17}
  gaussian: [first, second, fourth]
queries:
  - {eps: 0.0014}
  - {eps: 0.0016}
  - {eps: 0.002, delta: 0.14}
