#!/usr/bin/env python3
"""What makes a committed report checkable against a rerun of its study.

make_report.py calls `section(rep, meta, ok, metrics)`: a "Reproducibility" section with the
rgbdlab version (git describe of the checkout that holds this script, `-dirty` when a tracked file
outside reports/ differs from it), the study file's sha256, the clock of the runs, and the noise
each metric may have between reruns; and REPORT_DIR/reproduce.json with the same, plus every ok
run's metrics as the "Every run" table prints them.

    python3 reports/reproducibility.py check COMMITTED_REPORT_DIR RERUN_REPORT_DIR

compares two reproduce.json files (the committed report's and a fresh report of a rerun of its
study) with the committed one's noise and prints one line per difference; exits 1 when a metric
differs beyond it, when the study file changed (sha256) or a run is missing, 0 otherwise.
Needs what make_report.py needs (report_io: numpy, matplotlib).
"""

import hashlib
import json
import math
import os
import subprocess
import sys

from report_io import fmt, number

# wall-clock times differ from run to run; with the modelled clock they are counted work at fixed
# costs, as deterministic as the rest
TIME_METRICS = ("timing_frame_ms_mean", "timing_frame_ms_p95", "timing_realtime_factor")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def git(*args):
    try:
        out = subprocess.run(["git", "-C", ROOT] + list(args), capture_output=True, text=True,
                             timeout=30, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip()


def version():
    """git describe of the checkout, -dirty when tracked files outside reports/ changed; else the
    release number of CMakeLists.txt."""
    described = git("describe", "--always", "--abbrev=10")
    if described is None:
        with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
            for line in f:
                if line.startswith("project(") and "VERSION" in line:
                    return line.split("VERSION")[1].split()[0]
        return "unknown"
    changed = git("status", "--porcelain", "--untracked-files=no", "--", ".", ":!reports")
    return described + ("-dirty" if changed else "")


def sha256(path):
    if not os.path.isfile(path) and not os.path.isabs(path):
        path = os.path.join(ROOT, path)
    try:
        with open(path, "rb") as f:
            return hashlib.sha256(f.read()).hexdigest()
    except OSError:
        return None


def load(path, default):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return default


def run_clock(row):
    """(clock, clock model, realtime) of a run, from its metrics.json and run.json."""
    timing = load(os.path.join(row.get("_dir", ""), "result", "metrics.json"), {}).get("timing", {})
    realtime = bool(load(os.path.join(row.get("_dir", ""), "run.json"), {}).get("realtime"))
    return timing.get("clock", "wall"), timing.get("clock_model"), realtime


def noise(metric, clock, realtime):
    """The relative difference a rerun may show: None (not checked) for wall-clock times, and for
    every metric of a real-time run on the wall clock (its times decide which frames are used);
    else 0 at the printed 4 significant digits."""
    if clock != "modelled" and (realtime or metric in TIME_METRICS):
        return None
    return 0.0


def section(rep, meta, ok, metrics):
    """Adds the Reproducibility section and writes reproduce.json beside report.md."""
    infos = [run_clock(r) for r in ok]
    clocks = sorted(set(i[:2] for i in infos), key=str)
    clock = clocks[0][0] if len(clocks) == 1 else "mixed"
    realtime = any(i[2] for i in infos)
    study = meta.get("source")
    data = {"study": study, "study_sha256": sha256(study) if study else None,
            "rgbdlab_version": version(), "clock": clock,
            "clock_model": clocks[0][1] if len(clocks) == 1 else None,
            "noise": {m: noise(m, clock, realtime) for m in metrics},
            "runs": {r["run_id"]: {m: fmt(number(r.get(m))) for m in metrics} for r in ok}}
    with open(os.path.join(rep.out_dir, "reproduce.json"), "w") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")
    checked = [m for m in metrics if data["noise"][m] is not None]
    unchecked = [m for m in metrics if data["noise"][m] is None]
    rep.add("## Reproducibility")
    rep.add()
    rep.add("- rgbdlab version: `%s`; study file `%s`, sha256 `%s`." % (
        data["rgbdlab_version"], study, data["study_sha256"]))
    rep.add("- Clock: %s%s." % (clock, " (model `%s`)" % data["clock_model"]
                                if data["clock_model"] else ""))
    rep.add("- Noise between reruns: none for %d metrics (the runs are deterministic: a rerun "
            "on any machine gives them to the printed 4 digits); %s." % (
                len(checked), "not checked: " + ", ".join("`%s`" % m for m in unchecked) +
                " (wall-clock times, and in real time all that they decide, differ from run to run)"
                if unchecked else "every metric is checked"))
    rep.add("- `reproduce.json` holds these numbers; `ci/check_report.sh` reruns the study and "
            "compares (`reports/reproducibility.py check`).")
    rep.add()


def check(committed_dir, rerun_dir):
    with open(os.path.join(committed_dir, "reproduce.json")) as f:
        old = json.load(f)
    with open(os.path.join(rerun_dir, "reproduce.json")) as f:
        new = json.load(f)
    problems = []
    if old.get("study_sha256") != new.get("study_sha256"):
        problems.append("study file changed: sha256 %s in the report, %s now" % (
            old.get("study_sha256"), new.get("study_sha256")))
    for run_id, values in old["runs"].items():
        if run_id not in new["runs"]:
            problems.append("%s: not in the rerun" % run_id)
            continue
        for metric, text in values.items():
            tol = old["noise"].get(metric)
            if tol is None:
                continue
            now = new["runs"][run_id].get(metric)
            a, b = number(text), number(now)
            if a is None or b is None:
                same = text == now
            else:
                same = text == now or abs(a - b) <= tol * max(abs(a), abs(b)) or \
                    (math.isfinite(a) and a == b)
            if not same:
                problems.append("%s: %s = %s in the report, %s in the rerun" % (
                    run_id, metric, text, now))
    for p in problems:
        print("check_report: " + p)
    print("check_report: %s: %d runs, %s" % (committed_dir, len(old["runs"]),
                                            "%d differences" % len(problems) if problems
                                            else "the rerun gives the report's numbers"))
    return 1 if problems else 0


if __name__ == "__main__":
    if len(sys.argv) != 4 or sys.argv[1] != "check":
        sys.exit("usage: reproducibility.py check COMMITTED_REPORT_DIR RERUN_REPORT_DIR")
    sys.exit(check(sys.argv[2], sys.argv[3]))
