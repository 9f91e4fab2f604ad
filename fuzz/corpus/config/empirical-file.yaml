units: {length: m, angle: deg}
chain:
  links:
    - {length: 1, joint_error: {family: empirical, file: angles.csv, column: error, bandwidth: 0.1}}
    - {length: 0.5, end_frame_error: {file: plain.csv}}
methods: {fourier: true}
grids: {polar: {r_max: 2, r_count: 4, phi_count: 4}}
