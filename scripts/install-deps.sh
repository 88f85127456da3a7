#!/usr/bin/env bash
# Installs the Debian 12 packages that building, running and testing vodoe need.
#   scripts/install-deps.sh          build + run + test dependencies
#   scripts/install-deps.sh --peers  also the peer tools used to regenerate fixtures and
#                                    run the side-by-side benchmarks (R/car, Octave, SLICOT, numpy;
#                                    yaml and colorama for rpg_trajectory_evaluation, tests/peers/trajectory_peers.py)
# Idempotent: packages already present are skipped, so CI pays for apt only once per machine.
set -euo pipefail

build_pkgs=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libboost-program-options-dev libboost-math-dev
  libhdf5-dev libbullet-dev libyaml-cpp-dev librandom123-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox ccache python3
  chromium   # tests/browser: the report rendered in headless Chromium
  file       # cpack -G DEB finds the ELF files for dpkg-shlibdeps with it
  mold       # the linker of the builds when installed (cmake/build_speed.cmake): CI links ~220 programs
  clang-14 libclang-rt-14-dev   # the libFuzzer harnesses of fuzz/ (CI runs each for 30 s)
  slurm-wlm munge   # the one-node cluster of scripts/slurm/ and its test (sweep job arrays)
  python3-pandas python3-h5py   # tests/cli/export_readback.py: `vodoe export` read back by pandas
  python3-numpy python3-scipy   # tests/cli/external_ident_cli_test.cc: the numpy PO-MOESP of examples/ident/
)
mpi_pkgs=(libopenmpi-dev openmpi-bin)
peer_pkgs=(r-base-core r-cran-car octave octave-statistics octave-control libslicot-dev gfortran
           python3-numpy python3-scipy python3-statsmodels python3-yaml python3-colorama
           hyperfine)

want=("${build_pkgs[@]}")
for arg in "$@"; do
  case "$arg" in
    --peers) want+=("${peer_pkgs[@]}") ;;
    --mpi) want+=("${mpi_pkgs[@]}") ;;
    *) echo "install-deps.sh: unknown option '$arg' (expected --peers or --mpi)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
