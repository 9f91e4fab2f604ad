name: "\u00e9\x00"
units: {length: m, angle: deg}
chain: {links: [{length: 1e400}]}
