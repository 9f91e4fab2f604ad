units: {length: unit, angle: rad}
chain: {links: [{length: 0.01, range: [-1, 1]}], repeat: 100000}
fourier: {resolution: {tolerance: 1.0e-6}}
methods: {fourier: true, gaussian_first_order: true, gaussian_second_order: true}
grids: {cartesian: {x: [-1, 1], y: [-1, 1], x_count: 100000, y_count: 100000}}
