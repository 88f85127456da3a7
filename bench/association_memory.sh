#!/usr/bin/env bash
# Peak memory of `vodoe analyze` with `association: nearest` against its max_difference (issue 25,
# item 9): eighteen synthetic 60 s flights (TUM logs: MOCAP at 240 Hz, VO at 30 Hz, 13 MB in all),
# analysed with max_difference 0.02, 1, 10 and 1e9 s; /usr/bin/time -v's "Maximum resident set
# size" and the wall time of each, for every binary given.
#
# Usage: bash bench/association_memory.sh build/release/cli/vodoe [OTHER_VODOE…]
# Writes the logs and manifests under ${TMPDIR:-/tmp}/vodoe_association_memory/.
set -euo pipefail
dir=${TMPDIR:-/tmp}/vodoe_association_memory
mkdir -p "$dir/logs"
flights=18
for f in $(seq 1 $flights); do
  [[ -s $dir/logs/f${f}_mocap.txt ]] && continue
  # A circle of 1 m at 0.4 rad/s climbing slowly; VO = MOCAP + a random walk of 1 mm steps.
  awk -v rate=240 -v seconds=60 -v seed=$f 'BEGIN { srand(seed); n = rate * seconds;
    for (k = 0; k < n; ++k) { t = 100 + k / rate; printf "%.6f %.6f %.6f %.6f 0 0 0 1\n", t, cos(0.4 * t), sin(0.4 * t), 1 + 0.001 * t } }' \
    > "$dir/logs/f${f}_mocap.txt"
  awk -v rate=30 -v seconds=60 -v seed=$((f + 100)) 'BEGIN { srand(seed); n = rate * seconds; wx = wy = wz = 0;
    for (k = 0; k < n; ++k) { t = 100.0021 + k / rate; wx += 0.001 * (rand() - 0.5); wy += 0.001 * (rand() - 0.5); wz += 0.001 * (rand() - 0.5);
      printf "%.6f %.6f %.6f %.6f 0 0 0 1\n", t, cos(0.4 * t) + wx, sin(0.4 * t) + wy, 1 + 0.001 * t + wz } }' \
    > "$dir/logs/f${f}_vo.txt"
done
du -sh "$dir/logs"
for diff in 0.02 1 10 1e9; do
  {
    echo "name: association-memory"
    echo "ingest: {format: tum, association: nearest, max_difference: $diff}"
    echo "flights:"
    for f in $(seq 1 $flights); do echo "  - {name: f$f, vo: logs/f${f}_vo.txt, mocap: logs/f${f}_mocap.txt}"; done
  } > "$dir/manifest_$diff.yaml"
done
uptime
for vodoe in "$@"; do
  for diff in 0.02 1 10 1e9; do
    rm -rf "$dir/out"
    /usr/bin/time -v "$vodoe" analyze "$dir/manifest_$diff.yaml" --out "$dir/out" --no-report --threads 2 \
      >/dev/null 2>"$dir/time.txt" || { echo "$vodoe max_difference $diff failed:"; tail -3 "$dir/time.txt"; continue; }
    rss=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$dir/time.txt")
    wall=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$dir/time.txt")
    printf '%s  max_difference %-5s  peak RSS %7.1f MB  wall %s\n' "$vodoe" "$diff" "$(echo "$rss / 1024" | bc -l)" "$wall"
  done
done
