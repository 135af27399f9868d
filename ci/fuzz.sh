#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (libFuzzer + ASan + UBSan, into
# build-fuzz/) and fuzzes each for FUZZ_SECONDS (default 60), as many at once as there are
# cores, starting from its seeds (build-fuzz/fuzz/<target>.seeds). Prints each target's
# executions and coverage (libFuzzer's cov and ft). A crash, leak, timeout or out-of-memory fails
# the script; its input is left in build-fuzz/crashes/<target>/: fix the reader and keep the input
# under tests/fuzz/regressions/<target>/, where ctest replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${FUZZ_SECONDS:-60}
export CCACHE_BASEDIR=$PWD CCACHE_NOHASHDIR=1
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DRGBDLAB_FUZZ=ON >/dev/null
start=$SECONDS
cmake --build build-fuzz -j"$(nproc)"
echo "ci: fuzz: build: $((SECONDS - start)) s"

fuzz_one() {
  local name=$1 seconds=$2
  local out=build-fuzz/run/$name
  rm -rf "$out" && mkdir -p "$out/corpus" "$out/seeds" "$out/crashes"
  # libFuzzer reads corpora as folders: the seed files are copied into one
  while IFS= read -r seed; do
    [[ -n $seed ]] && cp -r "$seed" "$out/seeds/"
  done <"build-fuzz/fuzz/$name.seeds"
  if ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 "build-fuzz/fuzz/$name" \
    -max_total_time="$seconds" -timeout=60 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    -artifact_prefix="$out/crashes/" "$out/corpus" "$out/seeds" >"$out/log.txt" 2>&1; then
    local execs cov
    execs=$(grep -o 'stat::number_of_executed_units: [0-9]*' "$out/log.txt" | grep -o '[0-9]*$')
    cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$out/log.txt" | tail -1)
    echo "fuzz: $name: ${execs:-?} executions, $cov, corpus $(ls "$out/corpus" | wc -l) inputs"
  else
    echo "fuzz: $name: FAILED, input in $out/crashes/:" $(ls "$out/crashes")
    grep -m1 -A12 'ERROR:\|runtime error\|deadly signal\|out-of-memory\|timeout' "$out/log.txt" || tail -20 "$out/log.txt"
    return 1
  fi
}
export -f fuzz_one

ls build-fuzz/fuzz/*.seeds | xargs -n1 basename | sed 's/\.seeds$//' |
  xargs -P "$(nproc)" -I{} bash -c "fuzz_one {} $seconds"
