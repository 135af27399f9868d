#!/usr/bin/env bash
# Fails when a tracked C++ file is not clang-formatted (.clang-format at the repository root).
set -euo pipefail
cd "$(dirname "$0")/.."
bad=$(git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run --Werror 2>&1 | grep -oE '^[^:]+\.(cpp|hpp)' | sort -u || true)
if [[ -n $bad ]]; then
  echo "ci/format_check.sh: not clang-formatted (run clang-format -i):"
  echo "$bad"
  exit 1
fi
