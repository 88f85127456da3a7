#!/usr/bin/env bash
# Installs the build dependencies, builds vodoe (release preset) and runs every test with ctest.
#   scripts/test.sh             release build, all tests
#   scripts/test.sh --sanitize  debug build with ASan + UBSan (VODOE_TEST_QUICK=1 shrinks Monte Carlo sizes)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=release
[ "${1:-}" = "--sanitize" ] && preset=debug
bash scripts/install-deps.sh
# ccache (when installed) may reuse objects across clones in other folders.
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset" -j "$(nproc)"
ctest --preset "$preset"
