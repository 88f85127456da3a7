#!/usr/bin/env bash
# The power page (`vodoe power`, results/power_report.h) as a reader sees it: a small power study
# of a 2^2 campaign of short flights (2 Monte Carlo campaigns, r = 1 and 2, three responses), its
# power.html rendered in headless Chromium by chromium_page_check.py: the three response figures
# loaded (naturalWidth > 0), no console error, no failed load, and the sections a planner reads
# (the spurious-effect risk, the null sources' rates against alpha) on the page. The screenshot
# stays in OUT_DIR (power_page.png).
#   power_page_in_chromium.sh VODOE OUT_DIR
set -euo pipefail
vodoe=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$out"
mkdir -p "$out"
fail() { echo "power_page_in_chromium: $*" >&2; exit 1; }
cat >"$out/tiny.yaml" <<'YAML'
name: tiny
seed: 5
factors:
  - {name: height, unit: m, levels: [1, 2]}
  - {name: tav, unit: rad/s, levels: [0.2, 0.6]}
design: {type: full}
flight:
  trajectory: {laps: 1, hover_time: 1.0}
error_model:
  noise:
    source: cells
    cells:
      - {design_point: 0, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}
      - {design_point: 1, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [1.0e-2, 1.0e-2, 1.0e-2]}
      - {design_point: 2, N: [3.0e-4, 3.0e-4, 1.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}
      - {design_point: 3, N: [6.0e-4, 6.0e-4, 2.0e-4], K: [2.0e-2, 2.0e-2, 2.0e-2]}
YAML
"$vodoe" power "$out/tiny.yaml" --campaigns 2 --replicates 1,2 --threads 2 --responses N_x,K_x,e_max \
  --out "$out/power" >"$out/power.log" 2>&1 || { cat "$out/power.log"; fail "vodoe power failed"; }
! grep -q 'Figure not drawn' "$out/power/power.html" || fail "$out/power/power.html lists a figure that was not drawn"
/usr/bin/python3 "$here/chromium_page_check.py" "$out/power/power.html" --screenshot "$out/power_page.png" \
  --min-images 3 --json "$out/power_page.json" --expect-text "Spurious-effect risk" \
  --expect-text "needed r (MC / analytic)" --reject-text "NaN"
echo "power_page_in_chromium: the power page shows its 3 figures; screenshot $out/power_page.png"
