#!/usr/bin/env bash
# The main job: installs the dependencies, builds vodoe, and runs it on the embedded thesis
# scenario. Until the campaign runner (`vodoe run`) lands, the most complete job is the run
# sheet of the thesis campaign, written to out/thesis/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target vodoe
mkdir -p out/thesis
vodoe=build/release/cli/vodoe
"$vodoe" design --format json > out/thesis/design.json
"$vodoe" design --format csv > out/thesis/design.csv
"$vodoe" design | tee out/thesis/design.txt
echo "wrote out/thesis/design.{json,csv,txt}"
