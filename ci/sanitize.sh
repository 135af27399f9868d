#!/usr/bin/env bash
# Builds rgbdlab with AddressSanitizer and UndefinedBehaviorSanitizer (g++, into build-asan/) and
# runs the whole ctest suite on it. Any finding stops its process, so its test fails. -O1 -g1
# (line tables for the reports): at -O0 the simulation-heavy tests run several times longer.
set -euo pipefail
cd "$(dirname "$0")/.."
# ccache keys on paths relative to the checkout, so clones in other folders share the cache
export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DRGBDLAB_SANITIZE=address,undefined >/dev/null
start=$SECONDS
cmake --build build-asan -j"$(nproc)"
echo "ci: sanitize: build: $((SECONDS - start)) s"
# leaks count as findings too; the suppressions are third-party libraries' own
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:strict_string_checks=1:check_initialization_order=1
export LSAN_OPTIONS=suppressions=$PWD/ci/lsan.supp:print_suppressions=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# the end-to-end tests run about three times longer under the sanitizers than in Release
start=$SECONDS
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 2700
echo "ci: sanitize: ctest: $((SECONDS - start)) s"
