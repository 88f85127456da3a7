seed: 3
factors:
  - {name: a, unit: m, levels: [1, 2]}
  - {name: b, levels: ["x", "y"]}
  - {name: c, levels: [1, 2]}
design: {type: fractional, fraction: 1, generators: ["c = a*b"], replicates: 2, blocks: 2}
limits: {max_flights: 10}
