#!/usr/bin/env bash
# The main job: installs the dependencies, builds vodoe, and takes the embedded thesis scenario
# through the whole thesis procedure on 16 simulated flights (scripts/thesis_pipeline.py):
# run sheet, flights, Allan-variance noise terms, PO-MOESP models and their characteristics,
# 2-way ANOVA of each, and an Allan-deviation figure. Results go to out/thesis/ (or $1).
# It becomes `vodoe run` when the campaign runner lands.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target vodoe
out=${1:-out/thesis}
python3 scripts/thesis_pipeline.py build/release/cli/vodoe "$out"
