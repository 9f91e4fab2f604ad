units: {length: mm, angle: deg}
chain: {links: [{length: 2, joint_error: {family: uniform, width: 360}}, {length: 1, joint_error: {family: wrapped_normal, stddev: 1}}]}
fourier: {tolerance: 1e-10, frame: tool}
methods: {fourier: true}
grids: {cartesian: {x: [-1, 1], y: [-1, 1], count: 1}}
