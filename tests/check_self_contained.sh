#!/usr/bin/env bash
# Checks that the repository is self-contained: no test, test definition, script or CI file
# refers to the steering repository's shared folder (../shared, VODOE_SHARED_DIR): what a test
# reads is in tests/fixtures/. Prints every offending line and fails if there is one.
set -u
root=${1:-.}
cd "$root" || exit 2
hits=$(grep -rnE '\.\./shared/|VODOE_SHARED|/work/shared' tests scripts .ci cmake CMakeLists.txt \
         --include='*.cc' --include='*.h' --include='*.txt' --include='*.cmake' --include='*.sh' \
         --include='*.py' --include='*.R' --include='*.m' --include='*.js' --include='*.json' --include=run \
         2>/dev/null | grep -v '^tests/check_self_contained.sh:')
if [ -n "$hits" ]; then
  echo "self-contained: these lines refer to ../shared; copy the data into tests/fixtures/ instead:"
  echo "$hits"
  exit 1
fi
echo "self-contained: no test, script or CMake file refers to ../shared"
