#!/usr/bin/env bash
# Runs each libFuzzer harness of fuzz/ for SECONDS, two at a time, on a corpus seeded from the
# test fixtures, the scenarios and fuzz/seeds/, and prints each one's executions. Exits non-zero
# when a harness finds a crash, a sanitizer report, a leak or a timeout; the input is kept as
# OUT_DIR/artifacts/HARNESS-crash-… (reproduce: OUT_DIR/HARNESS FILE) and must become a
# regression test.
#   bash fuzz/run.sh SECONDS [HARNESS...]     after fuzz/build.sh; default: every harness
# OUT_DIR is build/fuzz (VODOE_FUZZ_DIR overrides). The corpus grows in OUT_DIR/corpus/HARNESS
# from run to run. Runs at nice 15: it is meant to run beside other work.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${VODOE_FUZZ_DIR:-$root/build/fuzz}"
seconds="${1:?usage: fuzz/run.sh SECONDS [HARNESS...]}"
shift
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(scenario_fuzzer manifest_fuzzer table_fuzzer journal_fuzzer level_word_fuzzer)
mkdir -p "$out/artifacts" "$out/logs"

seeds() {  # the seed files of a harness
  case "$1" in
    scenario_fuzzer) ls "$root"/scenarios/*.yaml "$root"/fuzz/seeds/yaml/* ;;
    manifest_fuzzer) ls "$root"/docs/example_manifest.yaml "$root"/fuzz/seeds/yaml/* ;;
    # sort and awk read all of find's output: `head` would close the pipe early, find would die of
    # SIGPIPE and pipefail would end the run without a word once there are more than 60 fixtures.
    table_fuzzer) find "$root/tests/fixtures" \( -name '*.csv' -o -name '*.txt' \) -size -256k | sort | awk 'NR <= 60'
      ls "$root"/fuzz/seeds/table/* ;;
    journal_fuzzer) ls "$root"/tests/fixtures/journal/* ;;
    level_word_fuzzer) ls "$root"/fuzz/seeds/level_word/* ;;
  esac
}

dict() {
  case "$1" in
    scenario_fuzzer | manifest_fuzzer) echo "-dict=$root/fuzz/yaml.dict" ;;
  esac
}

run_one() {
  local name="$1" corpus="$out/corpus/$1" log="$out/logs/$1.log"
  mkdir -p "$corpus"
  seeds "$name" | while read -r f; do cp -n "$f" "$corpus/" 2>/dev/null || true; done ||
    { echo "fuzz $name: could not list its seed files" >&2; return 1; }
  local status=0
  # shellcheck disable=SC2046
  nice -n 15 "$out/$name" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$out/artifacts/$name-" $(dict "$name") "$corpus" >"$log" 2>&1 || status=$?
  local execs
  execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  if [ "$status" -ne 0 ]; then
    echo "fuzz $name: FINDING after $execs executions (exit $status); see $log and $out/artifacts/" >&2
    grep -m5 -E 'ERROR|runtime error|Test unit written' "$log" >&2 || true
    return 1
  fi
  echo "fuzz $name: $execs executions in $seconds s, corpus $(ls "$corpus" | wc -l) inputs, no finding"
}

failed=0
for ((i = 0; i < ${#harnesses[@]}; i += 2)); do
  pids=()
  for name in "${harnesses[@]:i:2}"; do
    run_one "$name" &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p" || failed=1; done
done
exit $failed
