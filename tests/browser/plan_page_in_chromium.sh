#!/usr/bin/env bash
# The design search's page (`vodoe plan --search`, results/plan_report.h) with a flight variant as
# a planner reads it: a tiny search of a 2^2 campaign of short flights (4 pilot flights per cell,
# one variant flying 3 laps at 2 m), its report.html rendered in headless Chromium by
# chromium_page_check.py — the front figure loaded, no console error, no failed load — and the
# variants' section on the page: each variant's heading, what it changes, its cells' shared
# pilot flights; plan.json's "flight_variants" and the table's lines agree. The screenshot stays
# in OUT_DIR (plan_page.png).
#   plan_page_in_chromium.sh VODOE OUT_DIR
set -euo pipefail
vodoe=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
fail() { echo "plan_page_in_chromium: $*" >&2; exit 1; }
cat >"$out/tiny.yaml" <<'YAML'
name: tiny
seed: 5
factors:
  - {name: height, unit: m, levels: [1, 2]}
  - {name: cam, levels: ['a', 'b']}
design: {type: full}
flight:
  physics_rate: 250
  factors: {tav: '', yaw_following: '', fixed_tav: 1.0}
  trajectory: {laps: 1, hover_time: 0.5, ground_time: 0.5, line_length: 0.5, climb_speed: 1.0,
               cruise_speed: 1.0, ramp_time: 1.0}
error_model:
  noise:
    source: cells
    cells:
      - {design_point: 0, N: [1.0e-4, 1.0e-4, 1.0e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}
      - {design_point: 1, N: [1.5e-4, 1.5e-4, 1.5e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}
      - {design_point: 2, N: [1.0e-4, 1.0e-4, 1.0e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}
      - {design_point: 3, N: [1.5e-4, 1.5e-4, 1.5e-4], K: [1.0e-3, 1.0e-3, 1.0e-3]}
analysis: {noise_model: nk}
studies:
  plan:
    responses: [N_x]
    sources: [height]
    search:
      max_replicates: 2
      pair_max_replicates: 0
      fractions: false
      pilot_flights: 4
      finalists: 2
      batch: 10
      max_campaigns: 10
      flight_variants:
        - {name: "3 laps at 2 m", cells: [{levels: {height: 2}, trajectory: {laps: 3}}]}
YAML
"$vodoe" plan "$out/tiny.yaml" --threads 2 --out "$out/plan" >"$out/plan.log" 2>&1 || { cat "$out/plan.log"; fail "vodoe plan failed"; }
grep -q "^flight variant '3 laps at 2 m': " "$out/plan.log" || { cat "$out/plan.log"; fail "the table has no line for the variant"; }
/usr/bin/python3 - "$out/plan/plan.json" <<'PY' || fail "plan.json's flight_variants are not as the page says"
import json, sys
j = json.load(open(sys.argv[1]))
v = j["search"]["flight_variants"]
assert [x["name"] for x in v] == ["the scenario's flight", "3 laps at 2 m"], v
cells = v[1]["cells"]
assert len(cells) == 4 and all(c["pilot_flights"] == 4 for c in cells), cells
# Standard order, height first: the 1 m cells hold the scenario's flights, the 2 m ones their own, longer.
assert [c["shared_with"] for c in cells] == ["the scenario's flight", None, "the scenario's flight", None], cells
assert [c["settings"] for c in cells] == ["", "trajectory.laps: 3", "", "trajectory.laps: 3"], cells
assert cells[1]["minutes"] > 1.5 * v[0]["cells"][1]["minutes"], (cells[1], v[0]["cells"][1])
assert cells[0]["minutes"] == v[0]["cells"][0]["minutes"]
assert v[1]["changes"] == ["trajectory.laps: 3 at height 2 (2 of 4 cells)"], v[1]["changes"]
assert v[1]["best"]["name"].endswith(", flight: 3 laps at 2 m") and v[1]["summary"], v[1]
for c in cells:
    assert c["responses"]["N_x"]["sd"] > 0 and c["responses"]["N_x"]["mean"] > 0, c
PY
/usr/bin/python3 "$here/chromium_page_check.py" "$out/plan/report.html" --screenshot "$out/plan_page.png" \
  --min-images 1 --json "$out/plan_page.json" --expect-text "Flight variants and their pilots" \
  --expect-text "Variant 1: 3 laps at 2 m" --expect-text "Changes: trajectory.laps: 3 at height 2 (2 of 4 cells)." \
  --expect-text "4, shared with 'the scenario's flight'" --expect-text "N_x sd" --reject-text "NaN"
echo "plan_page_in_chromium: the search page shows its front and the variants' pilots; screenshot $out/plan_page.png"
