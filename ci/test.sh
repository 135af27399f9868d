#!/usr/bin/env bash
# Installs what rgbdlab needs, builds it and runs every test. The README's test command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
bash ci/check_deps.sh
bash ci/format_check.sh
bash ci/build.sh Release
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 900
