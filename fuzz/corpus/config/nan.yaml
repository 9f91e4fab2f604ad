units: {length: m, angle: deg}
chain: {links: [{length: .nan}]}
