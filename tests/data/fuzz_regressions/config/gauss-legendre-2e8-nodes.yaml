units: {length: m, angle: deg}
chain: {links: [{length: 1}]}
fourier: {p_grid: {rule: gauss_legendre, p_max: 1, panels: 1000000, order: 200}}
