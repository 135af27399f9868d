#!/usr/bin/env bash
# The main job on a fresh machine: installs, builds Release, simulates the default corridor
# scenario and writes a dataset with a preview picture of a few frames.
set -euo pipefail
cd "$(dirname "$0")/.."
bash ci/setup.sh
bash ci/build.sh Release
out=${RGBDLAB_DEMO_OUT:-out/demo}
mkdir -p "$out"
build/bin/rgbdlab simulate scenes/scenarios/corridor_walk.yaml -o "$out/corridor_walk"
echo
echo "demo: dataset    $out/corridor_walk/ (TUM layout: rgb.txt depth.txt groundtruth.txt truth/ ...)"
echo "demo: preview    $out/corridor_walk/preview.png"
