#!/usr/bin/env bash
# The report of a logged campaign as a reader sees it: `vodoe analyze` of three public VO/MOCAP
# pairs of tests/fixtures/ingest (TUM fr1/xyz, EuRoC V1_02, rpg's V1_02; no factors: trials of one
# condition), its report.html rendered in headless Chromium by chromium_page_check.py, which
# checks the counts the page shows — three logged flights, none "simulated", none "completed" or
# failed — that there is no ANOVA section, that every figure loaded, and that the report holds the
# trajectory figures of every flight (top view, per axis, error along the path, RPE box plots: 4 × 3,
# counted by their alt text) and the pooled-trials section. The screenshot stays in
# OUT_DIR (logged_report.png).
#   logged_report_in_chromium.sh VODOE OUT_DIR
set -euo pipefail
vodoe=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
fixtures=$(cd "$here/../fixtures/ingest" && pwd)
rm -rf "$out"
mkdir -p "$out"
fail() { echo "logged_report_in_chromium: $*" >&2; exit 1; }
cat >"$out/manifest.yaml" <<YAML
name: public-pairs
ingest: {preset: evo}
flights:
  - {name: fr1_xyz, vo: $fixtures/fr1_xyz_rgbdslam.txt, mocap: $fixtures/fr1_xyz_groundtruth.txt}
  - {name: V1_02, vo: $fixtures/V102_full_estimate.txt, mocap: {path: $fixtures/V102_full_groundtruth.csv, format: euroc}}
  - {name: rpg_V1_02, vo: $fixtures/rpg_V1_02_estimate.txt, mocap: $fixtures/rpg_V1_02_groundtruth.txt}
YAML
"$vodoe" analyze "$out/manifest.yaml" --out "$out/analysis" >"$out/analyze.log" 2>&1 ||
  { cat "$out/analyze.log"; fail "vodoe analyze failed"; }
/usr/bin/python3 "$here/chromium_page_check.py" "$out/analysis/report.html" --screenshot "$out/logged_report.png" \
  --min-images 12 --json "$out/logged_report.json" \
  --expect-text "Trials pooled per cell" --expect-text "All trials (3 trials)" \
  --expect-text "fr1_xyz: trajectory, top view" --expect-text "rpg_V1_02: relative error per sub-trajectory length" \
  --expect-text "3 logged flights, trials of one condition without a design (no ANOVA)" \
  --expect-text "3 (3 logged, 3 with an identified model)" \
  --expect-text "All 3 logged flights were analysed and were identified." \
  --reject-text "simulated flights" --reject-text "completed," --reject-text "did not complete" \
  --reject-text "ANOVA of campaign"
# The trajectory figures, by their alt text: 4 per flight, every one loaded (checked above).
/usr/bin/python3 - "$out/logged_report.json" <<'PY' || fail "the trajectory figures are not all in the page"
import json, sys
images = json.load(open(sys.argv[1]))["images"]
kinds = ["Top view of the ground truth", "x, y and z of the ground truth", "Position error of", "Box plots of the relative"]
for flight in ["fr1_xyz", "V1_02", "rpg_V1_02"]:
    for kind in kinds:
        if not any(i["alt"].startswith(kind) and (" " + flight) in i["alt"] and i["width"] > 0 for i in images):
            sys.exit(f"missing or not loaded: {kind} … {flight}")
PY
echo "logged_report_in_chromium: the logged report shows 3 logged flights, no ANOVA and the 12 trajectory figures; screenshot $out/logged_report.png"
