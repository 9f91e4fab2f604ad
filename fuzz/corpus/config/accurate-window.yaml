units: {length: cm, angle: deg}
chain:
  base: {x: 1, y: 2, theta: 3}
  links:
    - {length: 1, nominal_angle: 30, joint_error: {family: wrapped_normal_paper_eq9, sigma2: 0.1}}
    - {length: 1, joint_error: {family: von_mises, kappa: 1e10, offset: 1}}
    - {length: 1, joint_error: {family: wrapped_cauchy, rho: 0.5}, length_error: {family: normal, stddev: 0.01}}
fourier: {p_max: 150, window: {kind: erfc, centre: 0.5, width: 0.1}, singular_terms: false, clamp_support: true, nonnegative: true}
methods: {fourier: true, exact: true, brute_force: {samples_per_joint: 3}, monte_carlo: {samples: 10, seed: 3}}
threads: 1
grids:
  full: {x: [-3, 3], y: [-3, 3], count: 3, theta_count: 4}
  orientation: {count: 8, range: [-10, 10]}
outputs: {npy: false, png: false, report: false}
queries: {target: {x: 1}, eps: 0.1, delta: [1, 2], radii: [0.5], hdr: [0.9], hdr_grid: 8, moments: false}
