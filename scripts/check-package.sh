#!/usr/bin/env bash
# Builds the Debian packages of vodoe from the release build (cpack -G DEB, one package per
# install component: vodoe, the tool; vodoe-dev, the C++ library) and tests that they install
# and work:
#   1. vodoe holds usr/bin/vodoe, usr/share/vodoe/scenarios/thesis.yaml and
#      usr/share/doc/vodoe/README.md; vodoe-dev holds the headers (usr/include/vodoe/…), the static
#      libraries and the CMake package (usr/lib/cmake/vodoe/); neither holds the other's files
#      (dpkg -x into a scratch folder, no root needed);
#   2. vodoe's Depends name the package of every shared library vodoe loads directly (readelf's
#      NEEDED entries, each looked up with dpkg -S), and gnuplot; vodoe-dev's name the package of
#      every dependency its CMake package finds (or a package that depends on it, such as
#      libboost-dev on libboost1.74-dev): what a clean machine must install, checked without one;
#   3. dpkg -i of both on this machine (as root; without root this step is skipped and said so),
#      then `vodoe --version` and `vodoe design` on the installed scenario from /usr/bin,
#      a check that /usr/include/vodoe holds byte for byte the headers that `cmake --install` of
#      the same build puts in a prefix (where scripts/check-consumer.sh, CI's step before this one,
#      compiles every one alone: they are not compiled alone a second time here), then
#      scripts/check-consumer.sh --installed /usr --no-headers (examples/consumer builds with
#      find_package(vodoe) from /usr, runs and scores), then
#      dpkg -r of both and a check that /usr/bin/vodoe and /usr/include/vodoe are gone.
# Step 3 installs on the machine itself rather than into a scratch root with `dpkg --root`:
# dpkg --root needs a whole Debian system in that root for the Depends and for running vodoe
# (a chroot), which this machine cannot bootstrap offline; dpkg -i checks the Depends against a
# real dpkg database and runs vodoe from where users get it, and step 2 covers what a machine
# with the build dependencies would otherwise hide.
#   scripts/check-package.sh [OUT_DIR]   the .debs are left in OUT_DIR (default build/release/package)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/release/package}
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target vodoe
rm -rf "$out"
cpack -G DEB --config build/release/CPackConfig.cmake -B "$out" >"$out.log" 2>&1 || { cat "$out.log"; exit 1; }
fail() { echo "check-package: $*" >&2; exit 1; }
deb=$(ls "$out"/vodoe_*.deb)
dev_deb=$(ls "$out"/vodoe-dev_*.deb)
echo "packages: $deb ($(du -k "$deb" | cut -f1) KiB), $dev_deb ($(du -k "$dev_deb" | cut -f1) KiB)"

# 1. The files.
root=$(mktemp -d /tmp/vodoe-deb-root.XXXXXX)
dev_root=$(mktemp -d /tmp/vodoe-dev-deb-root.XXXXXX)
trap 'rm -rf "$root" "$dev_root"' EXIT
dpkg -x "$deb" "$root"
dpkg -x "$dev_deb" "$dev_root"
for f in usr/bin/vodoe usr/share/vodoe/scenarios/thesis.yaml usr/share/doc/vodoe/README.md; do
  [ -e "$root/$f" ] || fail "$deb does not hold /$f"
done
for f in usr/include/vodoe/estimation/subspace/model_comparison.h usr/include/vodoe/sim/flight_simulator.h \
         usr/include/vodoe/doe/identification_bias.h usr/include/vodoe/results/flight_file.h \
         usr/lib/libvodoe_estimation.a usr/lib/libvodoe_sim.a usr/lib/libvodoe_doe.a usr/lib/libvodoe_results.a \
         usr/lib/libvodoe_scenarios.a usr/lib/cmake/vodoe/vodoeConfig.cmake usr/lib/cmake/vodoe/vodoeTargets.cmake \
         usr/lib/cmake/vodoe/vodoeConfigVersion.cmake usr/lib/cmake/vodoe/vodoe_imported_targets.cmake; do
  [ -e "$dev_root/$f" ] || fail "$dev_deb does not hold /$f"
done
[ ! -e "$root/usr/include" ] && [ ! -e "$root/usr/lib" ] || fail "$deb holds files of the library (usr/include or usr/lib)"
[ ! -e "$dev_root/usr/bin" ] && [ ! -e "$dev_root/usr/share/vodoe" ] || fail "$dev_deb holds files of the tool"
depends=$(dpkg-deb -f "$deb" Depends)
dev_depends=$(dpkg-deb -f "$dev_deb" Depends)
echo "vodoe Depends: $depends"
echo "vodoe-dev Depends: $dev_depends"

# names_package DEPENDS PKG: whether the Depends field DEPENDS names PKG (any alternative).
names_package() { tr ',|' '\n\n' <<<"$1" | awk '{print $1}' | grep -qxF "$2"; }

# 2. Every library vodoe needs comes from a package in Depends.
missing=0
for lib in $(readelf -d "$root/usr/bin/vodoe" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
  path=$(ldconfig -p | awk -v l="$lib" '$1 == l && /x86-64/ && !found {print $NF; found = 1}')
  [ -n "$path" ] || path=$(ldconfig -p | awk -v l="$lib" '$1 == l && !found {print $NF; found = 1}')
  [ -n "$path" ] || fail "the library $lib that vodoe needs is not installed here"
  pkg=$(dpkg -S "$(readlink -f "$path")" 2>/dev/null | head -1 | cut -d: -f1) || true
  [ -n "$pkg" ] || pkg=$(dpkg -S "$path" 2>/dev/null | head -1 | cut -d: -f1) || true
  if [ -z "$pkg" ] || ! names_package "$depends" "$pkg"; then
    echo "check-package: vodoe needs $lib (package ${pkg:-unknown}), which Depends does not name" >&2
    missing=1
  fi
done
grep -q gnuplot <<<"$depends" || fail "Depends does not name gnuplot, which the report needs"
[ "$missing" -eq 0 ] || exit 1
echo "vodoe's Depends covers every library vodoe loads and gnuplot"
# vodoe-dev: a file of each dependency that vodoeConfig.cmake finds (its find_dependency lines
# and the headers' includes), and the package that owns it here.
for f in /usr/include/eigen3/Eigen/Core /usr/include/boost/math/distributions/fisher_f.hpp \
         /usr/include/hdf5/serial/hdf5.h /usr/lib/x86_64-linux-gnu/cmake/bullet/BulletConfig-float64.cmake \
         /usr/lib/x86_64-linux-gnu/libBulletDynamics-float64.so /usr/include/yaml-cpp/yaml.h \
         /usr/include/Random123/philox.h /usr/include/nlohmann/json.hpp; do
  pkg=$(dpkg -S "$f" 2>/dev/null | head -1 | cut -d: -f1) || true
  [ -n "$pkg" ] || fail "$f, which vodoe-dev's users need, is not from a Debian package here"
  found=0
  if names_package "$dev_depends" "$pkg"; then
    found=1
  else  # or a package of Depends that depends on it (libboost-dev -> libboost1.74-dev)
    for dep in $(tr ',|' '\n\n' <<<"$dev_depends" | awk '{print $1}'); do
      if names_package "$(dpkg-query -W -f='${Depends}' "$dep" 2>/dev/null)" "$pkg"; then found=1; break; fi
    done
  fi
  [ "$found" -eq 1 ] || fail "vodoe-dev's users need $f (package $pkg), which its Depends does not name"
done
echo "vodoe-dev's Depends covers every dependency of find_package(vodoe)"

# 3. Install, run, build the consumer, remove.
if [ "$(id -u)" -ne 0 ]; then
  echo "check-package: not root, so the packages were not installed (dpkg -i needs root)"
  exit 0
fi
remove() { dpkg -r vodoe-dev vodoe >/dev/null 2>&1 || true; }
dpkg -i "$deb" "$dev_deb" >/dev/null || { remove; fail "dpkg -i $deb $dev_deb failed"; }
version=$(/usr/bin/vodoe --version) || { remove; fail "the installed vodoe --version failed"; }
/usr/bin/vodoe design /usr/share/vodoe/scenarios/thesis.yaml --format csv >/dev/null ||
  { remove; fail "the installed vodoe cannot read the installed scenario"; }
grep -qF "$(dpkg-deb -f "$deb" Version)" <<<"$version" ||
  { remove; fail "the installed vodoe says '$version', not the package's version"; }
echo "installed: $version (/usr/bin/vodoe), reads /usr/share/vodoe/scenarios/thesis.yaml"
prefix_copy=$(mktemp -d /tmp/vodoe-dev-prefix.XXXXXX)
cmake --install build/release --component dev --prefix "$prefix_copy" >/dev/null ||
  { rm -rf "$prefix_copy"; remove; fail "cmake --install build/release --component dev failed"; }
if ! diff -r "$prefix_copy/include/vodoe" /usr/include/vodoe >"$prefix_copy.diff"; then
  head -20 "$prefix_copy.diff" >&2; rm -rf "$prefix_copy" "$prefix_copy.diff"; remove
  fail "/usr/include/vodoe of vodoe-dev differs from the headers cmake --install puts in a prefix (above)"
fi
echo "/usr/include/vodoe: the $(find /usr/include/vodoe -name '*.h' | wc -l) headers of a prefix install, byte for byte" \
     "(check-consumer.sh compiles each alone there)"
rm -rf "$prefix_copy" "$prefix_copy.diff"
bash scripts/check-consumer.sh --installed /usr --no-headers ||
  { remove; fail "the library of vodoe-dev, installed in /usr, failed"; }
dpkg -r vodoe-dev vodoe >/dev/null
[ ! -e /usr/bin/vodoe ] || fail "dpkg -r vodoe left /usr/bin/vodoe"
[ ! -e /usr/include/vodoe ] && [ ! -e /usr/lib/cmake/vodoe ] || fail "dpkg -r vodoe-dev left /usr/include/vodoe or /usr/lib/cmake/vodoe"
echo "removed: dpkg -r vodoe-dev vodoe"
