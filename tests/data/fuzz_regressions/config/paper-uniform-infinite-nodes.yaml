units: {length: m, angle: deg}
chain: {links: [{length: 1}]}
fourier: {p_grid: {rule: paper_uniform, step: 1e308, count: 2}}
