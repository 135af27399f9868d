#!/usr/bin/env bash
# ci/check_report.sh -- does a committed study report match the code?
#
#   bash ci/check_report.sh [RGBDLAB_BINARY] [STUDY]
#
# Reruns evaluation/studies/STUDY.yaml (default paper000_static, the cheap one) into a temporary
# folder, makes its report there, and compares its reproduce.json with the committed
# reports/STUDY/reproduce.json (reports/reproducibility.py check): every metric the committed
# report states as free of noise must come out to its printed digits, and the study file must be
# the one the report was made from (sha256). Exits 0 when they agree, 1 when they differ, 2 when
# the rerun fails. RGBDLAB_CHECK_KEEP=1 keeps the temporary folder.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build/bin/rgbdlab}"
study="${2:-paper000_static}"
py="${RGBDLAB_PYTHON:-}"
if [[ -z "$py" ]]; then
  if [[ -x /usr/bin/python3 ]]; then py=/usr/bin/python3; else py=python3; fi
fi
committed="$root/reports/$study"
if [[ ! -f "$committed/reproduce.json" ]]; then
  echo "check_report: $committed/reproduce.json: no such file" >&2
  exit 2
fi
tmp="$(mktemp -d "${TMPDIR:-/tmp}/rgbdlab_check_report.XXXXXX")"
if [[ "${RGBDLAB_CHECK_KEEP:-0}" != 1 ]]; then trap 'rm -rf "$tmp"' EXIT; fi
start=$SECONDS
if ! "$bin" sweep "$root/evaluation/studies/$study.yaml" -o "$tmp/sweep" -j 2 >"$tmp/sweep.log" 2>&1 ||
  ! RGBDLAB_REPORT_SCRIPT="$root/reports/make_report.py" "$bin" report "$tmp/sweep" -o "$tmp/report" \
    >"$tmp/report.log" 2>&1; then
  echo "check_report: $study: the rerun failed:" >&2
  tail -5 "$tmp/sweep.log" "$tmp/report.log" >&2 || true
  exit 2
fi
echo "check_report: $study rerun and reported in $((SECONDS - start)) s"
"$py" "$root/reports/reproducibility.py" check "$committed" "$tmp/report"
