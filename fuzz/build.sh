#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang-14 under AddressSanitizer + UBSan,
# compiling only the reader sources each harness fuzzes (a dozen files, not the project), so
# that CI pays a minute for them, not a second build. What the readers link to but never run
# on these inputs (the simulator's option checks, the identification's method names, …) comes
# uninstrumented from the static libraries of an existing build:
#   bash fuzz/build.sh [OUT_DIR [LIB_DIR [HARNESS...]]]   default OUT_DIR build/fuzz,
#                                                         LIB_DIR build/release, every harness
# Needs clang-14 and libclang-rt-14-dev (scripts/install-deps.sh). Each source is compiled once
# for all harnesses, through ccache when present.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build/fuzz}"
libs="${2:-$root/build/release}"
for l in doe sim estimation; do
  [ -f "$libs/libvodoe_$l.a" ] || { echo "fuzz/build.sh: $libs/libvodoe_$l.a is missing; build the release preset first" >&2; exit 1; }
done
mkdir -p "$out/obj" "$out/generated"
touch "$out/obj/.started"
sleep 1  # objects written from now on are newer than the stamp
cxx=clang++-14
command -v ccache >/dev/null && cxx="ccache clang++-14"
link_flags=()
command -v mold >/dev/null && link_flags=(-fuse-ld=mold)  # as cmake/build_speed.cmake
flags=(-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined
       -fno-sanitize-recover=undefined -I"$root" -I"$root/scenarios" -I/usr/include/eigen3
       -I/usr/include/bullet -DBT_USE_DOUBLE_PRECISION
       -DVODOE_VERSION=\"fuzz\" -DEIGEN_DONT_PARALLELIZE
       -DVODOE_FUZZ_JOURNAL_SEED=\"$root/tests/fixtures/journal/small.journal\")

# The embedded scenarios, as the CMake build generates them (scenario.cc refers to them).
cmake -DOUTPUT="$out/generated/embedded_scenarios.cc" "-DINPUTS=$(ls "$root"/scenarios/*.yaml | paste -sd';')" \
      -P "$root/cmake/embed_scenarios.cmake"

# The reader sources each harness instruments (relative to the root).
yaml_sources=(doe/yaml_reader.cc doe/scenario.cc doe/scenario_sections.cc doe/analysis_spec.cc
              doe/study_spec.cc doe/resource_limits.cc doe/level_word.cc doe/design.cc doe/blocking.cc doe/factor.cc
              doe/fractional_factorial.cc doe/generator_parser.cc)
manifest_sources=("${yaml_sources[@]}" doe/manifest.cc)
table_sources=(doe/delimited_text.cc results/csv_table.cc doe/flight_log.cc)
journal_sources=(results/flight_journal.cc results/journal_line.cc doe/campaign_result.cc)
level_word_sources=(doe/level_word.cc)

compile() {  # source (relative) -> object path on stdout
  local src="$1" obj="$out/obj/$(echo "$1" | tr '/' '_').o"
  local path="$root/$src"
  [ -f "$path" ] || path="$src"
  # Once per invocation (headers change too; ccache makes an unchanged file a cache hit).
  if [ ! "$obj" -nt "$out/obj/.started" ]; then
    rm -f "$obj"
    $cxx "${flags[@]}" -c "$path" -o "$obj" >&2 || true
  fi
  echo "$obj"
}

link() {  # name sources...
  local name="$1"; shift
  local objs=()
  local obj
  for s in "$@" "fuzz/${name}.cc"; do
    obj="$(compile "$s")"
    [ -f "$obj" ] || { echo "fuzz/build.sh: compiling $s failed" >&2; exit 1; }
    objs+=("$obj")
  done
  $cxx "${flags[@]}" "${link_flags[@]}" -fsanitize=fuzzer "${objs[@]}" "$(compile "$out/generated/embedded_scenarios.cc")" \
       "$libs/libvodoe_doe.a" "$libs/libvodoe_sim.a" "$libs/libvodoe_estimation.a" \
       -lBulletDynamics-float64 -lBulletCollision-float64 -lLinearMath-float64 -fopenmp -lyaml-cpp -o "$out/$name"
  echo "built $out/$name" >&2
}

wanted=("${@:3}")
[ ${#wanted[@]} -gt 0 ] || wanted=(scenario_fuzzer manifest_fuzzer table_fuzzer journal_fuzzer level_word_fuzzer)
for h in "${wanted[@]}"; do
  case "$h" in
    scenario_fuzzer) link scenario_fuzzer "${yaml_sources[@]}" ;;
    manifest_fuzzer) link manifest_fuzzer "${manifest_sources[@]}" ;;
    table_fuzzer) link table_fuzzer "${table_sources[@]}" ;;
    journal_fuzzer) link journal_fuzzer "${journal_sources[@]}" ;;
    level_word_fuzzer) link level_word_fuzzer "${level_word_sources[@]}" ;;
    *) echo "fuzz/build.sh: unknown harness '$h'" >&2; exit 2 ;;
  esac
done
