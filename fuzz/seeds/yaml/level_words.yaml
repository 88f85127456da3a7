factors:
  - {name: light, levels: [100, NaN]}
  - {name: h, levels: [1, 0x1p3, 1e400, 1_000, .inf, "q"]}
