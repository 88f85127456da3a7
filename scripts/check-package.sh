#!/usr/bin/env bash
# Builds the Debian package of vodoe from the release build (cpack -G DEB) and tests that it
# installs and runs like a tool:
#   1. the package holds usr/bin/vodoe, usr/share/vodoe/scenarios/thesis.yaml and
#      usr/share/doc/vodoe/README.md (dpkg -x into a scratch folder, no root needed);
#   2. its Depends name the package of every shared library vodoe loads directly (readelf's
#      NEEDED entries, each looked up with dpkg -S), and gnuplot: what a clean machine must
#      install for it, checked without a clean machine;
#   3. dpkg -i on this machine (as root; without root this step is skipped and said so), then
#      `vodoe --version` and `vodoe design` on the installed scenario from /usr/bin, then
#      dpkg -r and a check that /usr/bin/vodoe is gone.
# Step 3 installs on the machine itself rather than into a scratch root with `dpkg --root`:
# dpkg --root needs a whole Debian system in that root for the Depends and for running vodoe
# (a chroot), which this machine cannot bootstrap offline; dpkg -i checks the Depends against a
# real dpkg database and runs vodoe from where users get it, and step 2 covers what a machine
# with the build dependencies would otherwise hide.
#   scripts/check-package.sh [OUT_DIR]   the .deb is left in OUT_DIR (default build/release/package)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/release/package}
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target vodoe
rm -rf "$out"
cpack -G DEB --config build/release/CPackConfig.cmake -B "$out" >"$out.log" 2>&1 || { cat "$out.log"; exit 1; }
deb=$(ls "$out"/vodoe_*.deb)
echo "package: $deb ($(du -k "$deb" | cut -f1) KiB)"
fail() { echo "check-package: $*" >&2; exit 1; }

# 1. The files.
root=$(mktemp -d /tmp/vodoe-deb-root.XXXXXX)
trap 'rm -rf "$root"' EXIT
dpkg -x "$deb" "$root"
for f in usr/bin/vodoe usr/share/vodoe/scenarios/thesis.yaml usr/share/doc/vodoe/README.md; do
  [ -e "$root/$f" ] || fail "$deb does not hold /$f"
done
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"

# 2. Every library vodoe needs comes from a package in Depends.
missing=0
for lib in $(readelf -d "$root/usr/bin/vodoe" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
  path=$(ldconfig -p | awk -v l="$lib" '$1 == l && /x86-64/ && !found {print $NF; found = 1}')
  [ -n "$path" ] || path=$(ldconfig -p | awk -v l="$lib" '$1 == l && !found {print $NF; found = 1}')
  [ -n "$path" ] || fail "the library $lib that vodoe needs is not installed here"
  pkg=$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | head -1 | cut -d: -f1) || true
  [ -n "$pkg" ] || pkg=$(dpkg -S "$path" 2>/dev/null | head -1 | cut -d: -f1) || true
  if [ -z "$pkg" ] || ! tr ',|' '\n\n' <<<"$depends" | awk '{print $1}' | grep -qxF "$pkg"; then
    echo "check-package: vodoe needs $lib (package ${pkg:-unknown}), which Depends does not name" >&2
    missing=1
  fi
done
grep -q gnuplot <<<"$depends" || fail "Depends does not name gnuplot, which the report needs"
[ "$missing" -eq 0 ] || exit 1
echo "Depends covers every library vodoe loads and gnuplot"

# 3. Install, run, remove.
if [ "$(id -u)" -ne 0 ]; then
  echo "check-package: not root, so the package was not installed (dpkg -i needs root)"
  exit 0
fi
dpkg -i "$deb" >/dev/null || { dpkg -r vodoe >/dev/null 2>&1 || true; fail "dpkg -i $deb failed"; }
version=$(/usr/bin/vodoe --version) || { dpkg -r vodoe >/dev/null; fail "the installed vodoe --version failed"; }
/usr/bin/vodoe design /usr/share/vodoe/scenarios/thesis.yaml --format csv >/dev/null ||
  { dpkg -r vodoe >/dev/null; fail "the installed vodoe cannot read the installed scenario"; }
grep -qF "$(dpkg-deb -f "$deb" Version)" <<<"$version" ||
  { dpkg -r vodoe >/dev/null; fail "the installed vodoe says '$version', not the package's version"; }
echo "installed: $version (/usr/bin/vodoe), reads /usr/share/vodoe/scenarios/thesis.yaml"
dpkg -r vodoe >/dev/null
[ ! -e /usr/bin/vodoe ] || fail "dpkg -r vodoe left /usr/bin/vodoe"
echo "removed: dpkg -r vodoe"
