#!/usr/bin/env bash
# End-to-end test of the HTML report as a reader sees it: a small `vodoe run` of the embedded
# thesis scenario (2 Monte Carlo campaigns, so that every figure has something to draw), its
# report.html, and the `vodoe report --self-contained` page of the same results alone in a
# folder, each rendered in headless Chromium by chromium_page_check.py: every figure loaded
# (naturalWidth > 0), no console error, no failed load. The screenshots stay in OUT_DIR
# (report.png, report_self_contained.png) for CI to keep.
#   report_in_chromium.sh VODOE OUT_DIR
set -euo pipefail
vodoe=$1
out=$2
here=$(cd "$(dirname "$0")" && pwd)
# The figures of results/report_figures.h; each must be drawn and shown — but identification_bias,
# which needs flights of the state-space error component alone (the thesis scenario's error is
# the noise model; tests/results/report_test.cc draws it from such flights).
figures=10
allowed_missing='identification_bias.png</b> (Identified models against the true dynamics): nothing to draw: no flight carries'
rm -rf "$out"
mkdir -p "$out"
fail() { echo "report_in_chromium: $*" >&2; exit 1; }

"$vodoe" run --out "$out/run" --replicates 2 >"$out/run.log" 2>&1 || { cat "$out/run.log"; fail "vodoe run failed"; }
missing=$(sed -n '/Figures not drawn/,/<\/div>/p' "$out/run/report.html" | grep '^<li>' | grep -vF "$allowed_missing" || true)
if [ -n "$missing" ]; then
  echo "$missing"
  fail "$out/run/report.html lists figures that were not drawn"
fi
/usr/bin/python3 "$here/chromium_page_check.py" "$out/run/report.html" --screenshot "$out/report.png" \
  --min-images "$figures" --json "$out/report.json"

"$vodoe" report "$out/run/results.h5" --out "$out/self_contained" --self-contained >"$out/report.log" 2>&1 ||
  { cat "$out/report.log"; fail "vodoe report --self-contained failed"; }
[ "$(ls -A "$out/self_contained")" = "report.html" ] ||
  fail "vodoe report --self-contained wrote more than report.html: $(ls -A "$out/self_contained" | tr '\n' ' ')"
! grep -q 'src="figures/' "$out/self_contained/report.html" ||
  fail "the self-contained page still refers to figures/"
embedded=$(grep -o 'src="data:image/png;base64,' "$out/self_contained/report.html" | wc -l)
[ "$embedded" -eq "$figures" ] || fail "the self-contained page embeds $embedded figures, not $figures"
/usr/bin/python3 "$here/chromium_page_check.py" "$out/self_contained/report.html" \
  --screenshot "$out/report_self_contained.png" --min-images "$figures" --json "$out/report_self_contained.json"
echo "report_in_chromium: both pages show their $figures figures; screenshots $out/report.png, $out/report_self_contained.png"
