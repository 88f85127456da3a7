#!/usr/bin/env bash
# The runner's overhead per flight for an external identification method (issue 23): `vodoe run`
# of the thesis state-space campaign (scenarios/thesis_state_space.yaml, identified from u = VO
# position only) with po-moesp alone, and with po-moesp plus an external method whose command is
# trivial (/bin/cp of a fixed, valid answer), on the same flights. The difference per flight,
# less the trivial command's own time (the same cp started as many times from bash), in wall time
# and in CPU time (user + system of vodoe and its children, /usr/bin/time), is what
# vodoe adds per flight and input: the input file, the spawn, the wait, the JSON answer, its
# checks and the scoring of the model (characteristics, predictor, comparison with the truth).
#   bench/external_ident_overhead.sh [VODOE] [CAMPAIGNS] [THREADS]    # defaults: build/release/cli/vodoe 13 2
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
vodoe=${1:-$here/../build/release/cli/vodoe}
campaigns=${2:-13}
threads=${3:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/answer.json" <<'JSON'
{"A": [[0.9,0,0],[0,0.8,0],[0,0,0.7]], "B": [[0.01,0,0],[0,0.01,0],[0,0,0.01]], "C": [[1,0,0],[0,1,0],[0,0,1]],
 "K": [[0.2,0,0],[0,0.2,0],[0,0,0.2]], "innovation_cov": [[1e-6,0,0],[0,1e-6,0],[0,0,1e-6]]}
JSON
scenario() {  # $1: the methods list
  sed '/^analysis:/,$d' "$here/../scenarios/thesis_state_space.yaml"
  printf 'analysis:\n  ident:\n    methods: %s\n    inputs: [vo_position]\n    order: 3\n    block_rows: 10\n    feedthrough: false\n' "$1"
}
scenario "[po-moesp]" > "$work/base.yaml"
scenario "[po-moesp, {name: trivial, command: [/bin/cp, \"$work/answer.json\", \"{out}\"]}]" > "$work/external.yaml"
runs=$("$vodoe" design "$work/base.yaml" --format csv | tail -n +2 | wc -l)
flights=$((runs * campaigns))
seconds() { local s e; s=$(date +%s.%N); "$@" > /dev/null; e=$(date +%s.%N); echo "$e - $s" | bc -l; }
# CPU seconds (user + system, the waited-for children included: the commands' own CPU), which the
# load of other processes on the machine changes far less than the wall time.
cpu() { /usr/bin/time -f '%U %S' -o "$work/cpu.txt" "$@" > /dev/null; awk '{print $1 + $2}' "$work/cpu.txt"; }
"$vodoe" run "$work/base.yaml" --out "$work/warm" --replicates 1 --threads "$threads" --no-report > /dev/null
t_base=$(seconds "$vodoe" run "$work/base.yaml" --out "$work/base" --replicates "$campaigns" --threads "$threads" --no-report)
t_ext=$(seconds "$vodoe" run "$work/external.yaml" --out "$work/external" --replicates "$campaigns" --threads "$threads" --no-report)
# The command's own time: the same number of cp runs from a shell (fork + exec + cp), one at a time.
touch "$work/out.json"
t_cmd=$(seconds bash -c "for i in \$(seq $flights); do /bin/cp '$work/answer.json' '$work/out.json'; done")
c_base=$(cpu "$vodoe" run "$work/base.yaml" --out "$work/base_cpu" --replicates "$campaigns" --threads "$threads" --no-report)
c_ext=$(cpu "$vodoe" run "$work/external.yaml" --out "$work/external_cpu" --replicates "$campaigns" --threads "$threads" --no-report)
c_cmd=$(cpu bash -c "for i in \$(seq $flights); do /bin/cp '$work/answer.json' '$work/out.json'; done")
failed=$("$vodoe" export "$work/external/results.h5" --table bias | grep '^rel_h2_error,trivial,vo_position,,' | cut -d, -f16,17)
printf 'machine: %s, %s cores, load %s\n' "$(uname -srm)" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)"
printf 'flights: %d (%d campaigns x %d runs), threads %d; trivial method dropped (unstable,failed): %s\n' \
  "$flights" "$campaigns" "$runs" "$threads" "$failed"
printf 'vodoe run, po-moesp alone:           %.2f s\n' "$t_base"
printf 'vodoe run, + trivial external method: %.2f s\n' "$t_ext"
printf 'the trivial command alone, %d runs:   %.2f s (%.2f ms a run)\n' "$flights" "$t_cmd" "$(echo "1000 * $t_cmd / $flights" | bc -l)"
printf 'overhead per flight (wall x threads / flights, less the command): %.2f ms\n' \
  "$(echo "1000 * (($t_ext - $t_base) * $threads - $t_cmd) / $flights" | bc -l)"
printf 'wall time added per flight (the run'"'"'s own clock): %.2f ms\n' "$(echo "1000 * ($t_ext - $t_base) / $flights" | bc -l)"
printf 'CPU (user+sys, children included): alone %.2f s, + external %.2f s, the commands alone %.2f s\n' "$c_base" "$c_ext" "$c_cmd"
printf 'CPU added per flight, less the command'"'"'s own CPU: %.2f ms\n' "$(echo "1000 * ($c_ext - $c_base - $c_cmd) / $flights" | bc -l)"
printf 'load at the end: %s\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
