#!/usr/bin/env bash
# Checks the include directions of DESIGN.md: a module includes only itself and the modules
# below it. estimation <- nothing; sim <- nothing; doe <- sim, estimation; results <- doe (and
# what doe includes); cli <- all. Prints every offending include and fails if there is one.
set -u
root=${1:-.}
status=0
check() {
  local module=$1; shift
  local allowed="$module $*"
  while IFS= read -r line; do
    file=${line%%:*}
    inc=$(sed -E 's/.*#include *"([a-z_]+)\/.*/\1/' <<<"$line")
    case " $allowed " in *" $inc "*) ;; *)
      echo "layering: $line — $module/ may include only: $allowed"; status=1 ;;
    esac
  done < <(grep -rnE '^\s*#include *"(estimation|sim|doe|results|cli)/' "$root/$module" 2>/dev/null)
}
check estimation
check sim
check doe sim estimation scenarios
check results doe sim estimation
check cli results doe sim estimation
exit $status
