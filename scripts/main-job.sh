#!/usr/bin/env bash
# The main job: installs the dependencies, builds vodoe, and runs the embedded thesis campaign
# with `vodoe run`: 20 Monte Carlo replicates of the 16-flight 2^4 campaign, every flight
# simulated and analysed as the thesis did (noise terms vs truth, PO-MOESP model, characteristics,
# Kalman predictor), the 2-way ANOVA of every response per campaign, the HDF5 results file and
# the HTML report. Output: out/thesis/ (or $1), replaced on every run; $2 sets the replicates.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target vodoe
out=${1:-out/thesis}
replicates=${2:-20}
rm -rf "$out"
build/release/cli/vodoe run --out "$out" --replicates "$replicates"
echo "main job: results in $out/results.h5, report in $out/report.html"
