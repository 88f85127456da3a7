#!/usr/bin/env bash
# `vodoe allan` against the allantools peer as whole processes on one 10^6-sample CSV, timed side
# by side with hyperfine (Debian package `hyperfine`, installed by scripts/install-deps.sh --peers):
#   vodoe allan --csv F --column ex --rate 100                 (octave oadev, intervals with noise id)
#   vodoe allan --csv F --column ex --rate 100 --fit nkgm      (the same plus the noise-term fit)
#   vodoe allan ... --stream                                   (block-streamed, fixed alpha)
#   python3 bench/peers/allan_allantools.py F ex 100           (numpy.loadtxt + allantools.oadev, octave)
# and, when BEFORE=path/to/an/older/vodoe is given, that binary's `allan` on the same file.
#
# Usage: ALLANTOOLS_PATH=/tmp/allantools-src bash bench/peers/allan_whole_process.sh build/release/vodoe [SAMPLES]
# Writes the CSV to ${TMPDIR:-/tmp}/vodoe_allan_peer_SAMPLES.csv (t,ex: %.17g, standard normal,
# numpy default_rng(42)) and the hyperfine table to ${TMPDIR:-/tmp}/vodoe_allan_peer.md.
set -euo pipefail
vodoe=$1
samples=${2:-1000000}
here=$(cd "$(dirname "$0")" && pwd)
csv=${TMPDIR:-/tmp}/vodoe_allan_peer_${samples}.csv
: "${ALLANTOOLS_PATH:?set ALLANTOOLS_PATH to the directory holding the allantools package}"
if [[ ! -s $csv ]]; then
  /usr/bin/python3 - "$csv" "$samples" <<'PY'
import sys
import numpy as np
path, n = sys.argv[1], int(sys.argv[2])
y = np.random.default_rng(42).standard_normal(n)
t = np.arange(n) / 100.0
with open(path, "w") as f:
    f.write("t,ex\n")
    f.write("".join(f"{a!r},{b!r}\n" for a, b in zip(t.tolist(), y.tolist())))
PY
fi
ls -l "$csv"
cmds=("$vodoe allan --csv $csv --column ex --rate 100"
      "$vodoe allan --csv $csv --column ex --rate 100 --fit nkgm"
      "$vodoe allan --csv $csv --column ex --rate 100 --stream"
      "/usr/bin/python3 $here/allan_allantools.py $csv ex 100")
if [[ -n ${BEFORE:-} ]]; then
  cmds+=("$BEFORE allan --csv $csv --column ex --rate 100" "$BEFORE allan --csv $csv --column ex --rate 100 --fit nkgm")
fi
uptime
hyperfine --warmup 2 --runs "${RUNS:-10}" --export-markdown "${TMPDIR:-/tmp}/vodoe_allan_peer.md" "${cmds[@]}"
uptime
