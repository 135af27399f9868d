#!/usr/bin/env bash
# Configures and builds rgbdlab. Usage: ci/build.sh [BUILD_TYPE] (default Release), into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
build_type=${1:-Release}
# ccache keys on paths relative to the checkout, so clones in other folders share the cache
export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$build_type" -DRGBDLAB_WERROR=ON >/dev/null
cmake --build build -j"$(nproc)"
