#!/usr/bin/env bash
# ci/regression.sh -- a regression check: one run and the thresholds of its metrics.
#
#   bash ci/regression.sh [RGBDLAB_BINARY] [REGRESSION.yaml]
#
# Runs the one short, deterministic (non-realtime) `rgbdlab run` that REGRESSION.yaml (default
# ci/regression.yaml, the 3DLM corridor; ci/regression_*.yaml the others) names into a temporary
# folder, reads RUN/result/metrics.json and compares each metric with its threshold. Exits 0 when
# every metric is within its threshold; otherwise prints one line per crossed threshold, prefixed
# with the file's name ("regression: ate.rmse_m = 0.0412 above max 0.0300 (measured 0.0180 when
# the threshold was set)") and exits 1; a run that fails exits 2.
# The binary defaults to build/bin/rgbdlab; RGBDLAB_REGRESSION_KEEP=1 keeps the run folder;
# RGBDLAB_PYTHON picks the interpreter (default /usr/bin/python3, else python3).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bin="${1:-$root/build/bin/rgbdlab}"
spec="${2:-$root/ci/regression.yaml}"
py="${RGBDLAB_PYTHON:-}"
name="$(basename "$spec" .yaml)"
[[ $name == regression ]] && name=corridor_regression
if [[ -z "$py" ]]; then
  if [[ -x /usr/bin/python3 ]]; then py=/usr/bin/python3; else py=python3; fi
fi
if [[ ! -x "$bin" ]]; then
  echo "$name: $bin: not an executable rgbdlab binary" >&2
  exit 2
fi
if [[ ! -f "$spec" ]]; then
  echo "$name: $spec: no such file" >&2
  exit 2
fi

# A tiny YAML reader for the regression file (PyYAML when present, else the subset the file
# uses: nested block mappings, flow lists [a, b], flow mappings {k: v}, # comments).
read -r -d '' PYLIB <<'PYEOF' || true
import json, os, re, sys
def _scalar(s):
    s = s.strip()
    if len(s) >= 2 and s[0] == s[-1] and s[0] in "'\"":
        return s[1:-1]
    if s in ("true", "false"):
        return s == "true"
    if s in ("null", "~", ""):
        return None
    try:
        return int(s)
    except ValueError:
        pass
    try:
        return float(s)
    except ValueError:
        return s
def _split(s):
    out, depth, cur = [], 0, ""
    for c in s:
        if c in "[{": depth += 1
        if c in "]}": depth -= 1
        if c == "," and depth == 0:
            out.append(cur); cur = ""
        else:
            cur += c
    if cur.strip(): out.append(cur)
    return out
def _value(s):
    s = s.strip()
    if s.startswith("["):
        return [_value(x) for x in _split(s[1:-1])]
    if s.startswith("{"):
        d = {}
        for item in _split(s[1:-1]):
            k, v = item.split(":", 1)
            d[k.strip()] = _value(v)
        return d
    return _scalar(s)
def _strip_comment(line):
    q = None
    for i, c in enumerate(line):
        if q:
            if c == q: q = None
        elif c in "'\"":
            q = c
        elif c == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line
def load_yaml(path):
    try:
        import yaml
        with open(path) as f:
            return yaml.safe_load(f)
    except ImportError:
        pass
    root = {}
    stack = [(-1, root)]
    with open(path) as f:
        for n, raw in enumerate(f, 1):
            line = _strip_comment(raw.rstrip("\n")).rstrip()
            if not line.strip():
                continue
            ind = len(line) - len(line.lstrip(" "))
            m = re.match(r"^\s*([^:]+):(.*)$", line)
            if not m:
                sys.exit("regression: %s:%d: cannot read this line" % (path, n))
            key, rest = m.group(1).strip(), m.group(2).strip()
            while stack[-1][0] >= ind:
                stack.pop()
            parent = stack[-1][1]
            if rest == "":
                parent[key] = {}
                stack.append((ind, parent[key]))
            else:
                parent[key] = _value(rest)
    return root
PYEOF

# What to run, from the regression file.
mapfile -t cmd < <("$py" -c "$PYLIB
spec = sys.argv[1]; root = sys.argv[2]; NAME = sys.argv[3]
d = load_yaml(spec)
r = d.get('run') or sys.exit(NAME + ': %s: key run is missing' % spec)
for k in ('scenario', 'pipeline'):
    if k not in r: sys.exit(NAME + ': %s: key run.%s is missing' % (spec, k))
print(os.path.join(root, r['scenario']))
print('-c'); print(os.path.join(root, r['pipeline']))
if r.get('frames'): print('--frames'); print(r['frames'])
if r.get('seed') is not None: print('--seed'); print(r['seed'])
for s in r.get('set') or []: print('--set'); print(s)
for s in r.get('pipeline_set') or []: print('--pipeline-set'); print(s)
" "$spec" "$root" "$name")
if [[ ${#cmd[@]} -lt 3 ]]; then
  echo "$name: $spec: could not read the run to make" >&2
  exit 2
fi

tmp="$(mktemp -d "${TMPDIR:-/tmp}/rgbdlab_$name.XXXXXX")"
if [[ "${RGBDLAB_REGRESSION_KEEP:-0}" != 1 ]]; then
  trap 'rm -rf "$tmp"' EXIT
else
  echo "$name: keeping $tmp"
fi
start=$(date +%s)
if ! "$bin" run "${cmd[@]}" -o "$tmp/run" >"$tmp/log.txt" 2>&1; then
  echo "$name: rgbdlab run failed: $(tail -n 1 "$tmp/log.txt")" >&2
  exit 2
fi
wall=$(( $(date +%s) - start ))
metrics="$tmp/run/result/metrics.json"
if [[ ! -f "$metrics" ]]; then
  echo "$name: $metrics: not written by rgbdlab run" >&2
  exit 2
fi

"$py" -c "$PYLIB
spec, metrics, wall, NAME = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
d = load_yaml(spec)
th = d.get('thresholds') or sys.exit(NAME + ': %s: key thresholds is missing' % spec)
with open(metrics) as f:
    m = json.load(f)
failed, shown = [], []
for key, t in th.items():
    v = m
    for part in key.split('.'):
        v = v.get(part) if isinstance(v, dict) else None
    was = t.get('measured')
    note = '' if was is None else ' (measured %s when the threshold was set)' % was
    if not isinstance(v, (int, float)) or isinstance(v, bool):
        failed.append(NAME + ': %s = %s in %s, not a number%s' % (key, json.dumps(v), metrics, note))
        continue
    if 'max' in t and v > t['max']:
        failed.append(NAME + ': %s = %.6g above max %s%s' % (key, v, t['max'], note))
    elif 'min' in t and v < t['min']:
        failed.append(NAME + ': %s = %.6g below min %s%s' % (key, v, t['min'], note))
    else:
        lim = ('<= %s' % t['max']) if 'max' in t else ('>= %s' % t['min'])
        shown.append('%s = %.6g (%s)' % (key, v, lim))
for line in failed:
    print(line)
if failed:
    sys.exit(1)
print(NAME + ': ok in %s s: %s' % (wall, '; '.join(shown)))
" "$spec" "$metrics" "$wall" "$name"
