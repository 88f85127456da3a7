#!/usr/bin/env bash
# Checks vodoe as an installed C++ library, used from an install prefix and never from the build
# tree:
#   1. builds the release preset's vodoe (the tool and its static libraries) and installs it with
#      `cmake --install` into a fresh scratch prefix; the prefix must hold the headers, the
#      libraries and the CMake package;
#   2. every installed header compiles alone against the prefix (tests/installed_headers/);
#   3. examples/consumer, copied out of the repository, is configured against the prefix (CMAKE_PREFIX_PATH, no package
#      registry), and the check fails unless find_package(vodoe) took the prefix's package and
#      no compile or link line names the source or build tree; then it is built and run, and its
#      output must show the identification scored, the flight flown and stored, and the
#      version of the package.
#   scripts/check-consumer.sh                   steps 1-3 against build/release
#   scripts/check-consumer.sh --installed DIR   steps 2-3 against a vodoe already installed in DIR
#   scripts/check-consumer.sh --installed DIR --no-headers
#                                               step 3 alone (check-package.sh: /usr, from the
#                                               Debian packages, whose headers it first proves
#                                               byte for byte those that step 2 compiled alone)
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
fail() { echo "check-consumer: $*" >&2; exit 1; }
usage="usage: scripts/check-consumer.sh [--installed PREFIX [--no-headers]]"
installed=
headers=1
if [ "${1:-}" = --installed ]; then
  [ $# -eq 2 ] || { [ $# -eq 3 ] && [ "$3" = --no-headers ]; } || fail "$usage"
  installed=$2
  [ $# -eq 2 ] || headers=0
elif [ $# -ne 0 ]; then
  fail "$usage"
fi
version=$(sed -n 's/^project(vodoe VERSION \([0-9.]*\).*/\1/p' CMakeLists.txt)
[ -n "$version" ] || fail "no project(vodoe VERSION …) line in CMakeLists.txt"

scratch=$(mktemp -d /tmp/vodoe-consumer.XXXXXX)
trap 'rm -rf "$scratch"' EXIT
# The scratch folder is the ccache base: the same relative paths in every run, so a second run
# (and CI after a first) compiles nothing again.
export CCACHE_BASEDIR="$scratch" CCACHE_NOHASHDIR=1
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)

# 1. Build and install into the scratch prefix.
if [ -z "$installed" ]; then
  prefix=$scratch/prefix
  t0=$(date +%s)
  (export CCACHE_BASEDIR="$repo"
   cmake --preset release >/dev/null
   cmake --build --preset release -j "$(nproc)" --target vodoe >/dev/null)
  cmake --install build/release --prefix "$prefix" >"$scratch/install.log" ||
    { cat "$scratch/install.log"; fail "cmake --install build/release failed"; }
  for f in include/vodoe/estimation/subspace/model_comparison.h include/vodoe/sim/flight_simulator.h \
           include/vodoe/doe/identification_bias.h include/vodoe/results/flight_file.h \
           lib/libvodoe_estimation.a lib/libvodoe_sim.a lib/libvodoe_doe.a lib/libvodoe_results.a \
           lib/libvodoe_scenarios.a lib/cmake/vodoe/vodoeConfig.cmake lib/cmake/vodoe/vodoeConfigVersion.cmake \
           lib/cmake/vodoe/vodoeTargets.cmake; do
    [ -e "$prefix/$f" ] || fail "cmake --install did not install $f"
  done
  echo "installed into $prefix: $(find "$prefix/include/vodoe" -name '*.h' | wc -l) headers," \
       "$(ls "$prefix"/lib/libvodoe_*.a | wc -l) libraries, lib/cmake/vodoe ($(($(date +%s) - t0)) s)"
else
  prefix=$installed
fi
package_dir=
for d in "$prefix"/lib/cmake/vodoe "$prefix"/lib/*/cmake/vodoe "$prefix"/lib64/cmake/vodoe "$prefix"/share/cmake/vodoe; do
  if [ -f "$d/vodoeConfig.cmake" ]; then package_dir=$d; break; fi
done
[ -n "$package_dir" ] || fail "no vodoeConfig.cmake in $prefix/lib/cmake/vodoe (nor lib/*/, lib64/, share/)"

# configure SOURCE BUILD: against the prefix only. No package registry (a build tree could have
# registered itself there); CMAKE_PREFIX_PATH is searched before the system's folders.
configure() {
  cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
        -DCMAKE_EXPORT_COMPILE_COMMANDS=ON "${launcher[@]}" >"$2.log" 2>&1 ||
    { cat "$2.log"; fail "configuring $1 against $prefix failed"; }
  local found
  found=$(sed -n 's/^vodoe_DIR:PATH=//p' "$2/CMakeCache.txt")
  [ "$(readlink -f "$found")" = "$(readlink -f "$package_dir")" ] ||
    fail "$1 found vodoe in '$found', not in $package_dir"
}

# 2. Every installed header alone (~150 compiles, the dearest part of this check).
if [ "$headers" -eq 1 ]; then
  t0=$(date +%s)
  configure tests/installed_headers "$scratch/headers"
  cmake --build "$scratch/headers" -j "$(nproc)" >"$scratch/headers-build.log" 2>&1 ||
    { grep -E -A3 'FAILED|error' "$scratch/headers-build.log" | head -60; fail "an installed header does not compile alone (above)"; }
  echo "every installed header compiles alone: $(sed -n 's/^-- \([0-9]* headers\) in .*/\1/p' "$scratch/headers.log")" \
       "($(($(date +%s) - t0)) s)"
else
  echo "the installed headers alone: not compiled again (--no-headers)"
fi

# 3. The consumer, copied out of the repository as a user copies the template: nothing of the
# source or build tree may appear in its build then.
t0=$(date +%s)
cp -r examples/consumer "$scratch/consumer-src"
configure "$scratch/consumer-src" "$scratch/consumer"
cmake --build "$scratch/consumer" >"$scratch/consumer-build.log" 2>&1 ||
  { cat "$scratch/consumer-build.log"; fail "examples/consumer does not build against $prefix"; }
for f in compile_commands.json build.ninja; do
  if grep -qF "$repo/" "$scratch/consumer/$f"; then
    grep -F "$repo/" "$scratch/consumer/$f" | cut -c1-300 | head -5 >&2
    fail "the consumer's $f names vodoe's source or build tree ($repo), not only $prefix"
  fi
done
mkdir "$scratch/out"
output=$("$scratch/consumer/vodoe_consumer" "$scratch/out") || { echo "$output"; fail "vodoe_consumer failed"; }
echo "$output" | sed 's/^/  /'
expect() { grep -qE "$1" <<<"$output" || fail "vodoe_consumer's output has no line matching '$1'"; }
expect "^vodoe ${version//./\\.} as a library: PO-MOESP on 8 replicates"
expect '^replicate 7: \|eig A\| = '
expect '^eig_abs_1: truth 0\.9000, mean 0\.9[0-9]*, bias [-+]0\.00[0-9]*, rmse 0\.00[0-9]* over n = 8$'
expect '^rel_h2_error: mean 0\.0[01][0-9]*, '
expect '^flight: completed, .* VO samples; .*/flight\.h5 read back \(vo/error [0-9]+ x 3\)$'
expect '^vodoe_consumer: ok$'
[ -s "$scratch/out/flight.h5" ] || fail "vodoe_consumer wrote no $scratch/out/flight.h5"
echo "examples/consumer built against $prefix with find_package(vodoe) alone, ran and scored ($(($(date +%s) - t0)) s)"
