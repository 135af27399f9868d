#!/usr/bin/env bash
# The main job on a fresh machine: installs, builds Release, simulates the default corridor
# scenario and writes a dataset with a preview picture of a few frames, then runs a short study
# (paper 000 Table I: three ICP input filters on the desk pair, three seeds) and its report.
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

# a short study: 9 runs of `rgbdlab run`, results.sqlite, then report.md with its plots
# (--resume: a second demo reuses the runs already done)
build/bin/rgbdlab sweep evaluation/studies/paper000_static.yaml -o "$out/paper000_static" -j 2 --resume
build/bin/rgbdlab report "$out/paper000_static" -o "$out/paper000_static_report"
echo
echo "demo: study      $out/paper000_static/ (results.sqlite, results.csv, runs/)"
echo "demo: report     $out/paper000_static_report/report.md"
