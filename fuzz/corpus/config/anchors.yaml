units: {length: m, angle: deg}
chain:
  links: [&a {length: 1, joint_error: {family: mixture, components: [{weight: 0.5, family: uniform, width: 1}, {weight: 0.5, family: empirical, samples: [1, 2, 3]}]}}, *a]
methods: {fourier: true}
grids: {orientation: {count: 1}}
