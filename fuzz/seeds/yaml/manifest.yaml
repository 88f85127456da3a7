factors:
  - {name: h, levels: [1, 2, 3]}
flights:
  - {name: r1, vo: a.txt, mocap: b.txt, levels: {h: 1}}
  - {name: r2, vo: a.txt, mocap: b.txt, levels: {h: 2}, time_offset: 0.1}
ingest: {format: csv, columns: {t: t, x: x, y: y, z: z}, alignment: rigid}
