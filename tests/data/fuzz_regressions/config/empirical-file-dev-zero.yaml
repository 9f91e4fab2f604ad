units: {length: m, angle: deg}
chain: {links: [{length: 1, joint_error: {family: empirical, file: /dev/zero}}]}
