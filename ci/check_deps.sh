#!/usr/bin/env bash
# Fails when a module includes what it must not see (DESIGN.md "Ground truth is out of reach").
set -euo pipefail
cd "$(dirname "$0")/.."
status=0
check() {  # folder, forbidden include prefix regex, reason
  local hits
  hits=$(grep -rnE "#include +\"($2)/" "$1" 2>/dev/null || true)
  if [[ -n $hits ]]; then
    echo "ci/check_deps.sh: $1 must not include $2/ ($3):"
    echo "$hits"
    status=1
  fi
}
check slam 'sim|scenes|evaluation' 'SLAM sees only SensorFrame'
check core 'sim|scenes|slam|evaluation|apps' 'core is the bottom layer'
check evaluation/metrics 'slam|sim' 'metrics are pure functions of their inputs'
check sim 'slam|evaluation' 'the simulator knows nothing of SLAM'
# core/geometry is inside core: the core check above keeps it free of the layers that use it.
# Embree is included by core/geometry/embree_scene.hpp alone, so that one wrapper serves all
hits=$(grep -rnE '#include +<embree3/' --include='*.cpp' --include='*.hpp' \
  core scenes sim slam evaluation apps | grep -v '^core/geometry/embree_scene.hpp:' || true)
if [[ -n $hits ]]; then
  echo "ci/check_deps.sh: only core/geometry/embree_scene.hpp includes Embree:"
  echo "$hits"
  status=1
fi
exit $status
