#!/usr/bin/env bash
# Installs what rgbdlab needs, builds it and runs every test: the Release build and its ctest
# suite, the whole suite again under AddressSanitizer + UBSan (ci/sanitize.sh), and a bounded
# fuzzing of every reader (ci/fuzz.sh). The README's test command; each step prints its time.
# The last two run with CI_SANITIZE=1 and CI_FUZZ=1: they become the default once a run of each
# on the CI machine is clean (README.md, "Two commands").
set -euo pipefail
cd "$(dirname "$0")/.."
step() {
  local name=$1 start=$SECONDS
  shift
  "$@"
  echo "ci: $name: $((SECONDS - start)) s"
}
step setup bash ci/setup.sh
step checks bash -c 'bash ci/check_deps.sh && bash ci/format_check.sh'
step build bash ci/build.sh Release
step ctest ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
if [[ ${CI_SANITIZE:-0} == 1 ]]; then step sanitize bash ci/sanitize.sh; fi
if [[ ${CI_FUZZ:-0} == 1 ]]; then step fuzz bash ci/fuzz.sh; fi
echo "ci: all steps: $SECONDS s"
