units: {length: in, angle: rad}
chain: {links: [{length: 0, joint_error: {family: exact}}]}
fourier: {band_limit: 512, p_grid: {rule: trapezoid, step: 1e-300, count: 1000}, window: hann}
methods: {fourier: true}
grids: {polar: {r_max: 1e300, r_count: 1, phi_count: 1}}
