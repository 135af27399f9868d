#!/usr/bin/env python3
"""Fits a paper's computer as a clock model: a calibrated machine's unit costs, all scaled by one
factor alpha, chosen by least squares so that the paper's published registration times come out
of the work its registrations did.

    python3 evaluation/clock_models/fit_paper_preset.py paper000 BASE.yaml STATIC_SWEEP -o OUT.yaml
    python3 evaluation/clock_models/fit_paper_preset.py paper001 BASE.yaml T_SWEEP -o OUT.yaml

paper000 (Table I): the paper's ICP is PCL's point-to-point ICP with a k-d tree, so a registration
does points x iterations searched pairs. The points are the second frame's `points_used` (the
filtered cloud into ICP) of each ICP input in a sweep of evaluation/studies/paper000_static.yaml,
the iterations the paper's (29 / 26 / 21); its times 72.14 / 66.39 / 53.04 s.

paper001 (Table 5.14, ICP rows): 3DLM's ICP does points_used x iterations searched pairs per
registration (frames.csv of 3dlm_icp runs, the frames after the first); the mean per test T1..T8
(the run's matrix keys robot.max_linear_mps, robot.max_angular_dps, sensor.acquisition_hz, as in
Table 5.1) is fitted to the paper's mean time per registration of that test.

alpha = sum(t_i w_i) / sum(w_i^2) with w_i = BASE.searched_pair_ns x pairs_i; every cost of BASE
is multiplied by alpha. Prints each row's paper and modelled time and the residuals, and writes
them into OUT.yaml's fitted_to. Only the standard library is used.
"""

import argparse
import csv
import json
import math
import os
import sqlite3
import sys

COSTS = ["frame_ns", "pixel_ns", "filter_point_ns", "neighbour_search_ns", "projective_pair_ns",
         "searched_pair_ns", "keypoint_ns", "descriptor_comparison_ns", "ransac_test_ns",
         "map_point_ns", "loop_candidate_ns"]
P000 = {"rgbd_icp_raw": (72.14, 29), "rgbd_icp_random": (66.39, 26),
        "rgbd_icp_bionic": (53.04, 21)}
P001_TESTS = {"T1": (0.1, 20, 1), "T2": (0.2, 20, 1), "T3": (0.1, 40, 1), "T4": (0.2, 40, 1),
              "T5": (0.1, 20, 2), "T6": (0.2, 20, 2), "T7": (0.1, 40, 2), "T8": (0.2, 40, 2)}
P001_ICP_S = [1.18, 0.76, 1.15, 0.78, 1.60, 1.16, 1.68, 1.26]


def read_base(path):
    """The flat `key: value` lines of a clock model file (costs and name), and the fit block."""
    values = {}
    with open(path) as f:
        for line in f:
            if line.startswith(" ") or ":" not in line or line.startswith("#"):
                continue
            key, value = line.split(":", 1)
            values[key.strip()] = value.strip()
    return values


def runs(sweep_dir):
    db = sqlite3.connect("file:" + os.path.join(sweep_dir, "results.sqlite") + "?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    rows = [dict(r) for r in db.execute("SELECT * FROM runs WHERE status = 'ok'")]
    db.close()
    for r in rows:
        with open(os.path.join(sweep_dir, "runs", r["run_id"], "result", "frames.csv")) as f:
            r["_frames"] = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return rows


def stem(path):
    return os.path.splitext(os.path.basename(path or ""))[0]


def paper000_rows(sweep_dir):
    out = []
    for pipe, (seconds, iterations) in P000.items():
        points = [float(r["_frames"][1]["points_used"]) for r in runs(sweep_dir)
                  if stem(r["pipeline"]) == pipe and len(r["_frames"]) > 1]
        n = sum(points) / len(points)
        out.append(("%s: %.0f points x %d iterations" % (pipe, n, iterations), seconds,
                    n * iterations))
    return out


def paper001_rows(sweep_dir):
    out = []
    rows = [r for r in runs(sweep_dir) if stem(r["pipeline"]) == "3dlm_icp"]
    for k, (test, (v, w, hz)) in enumerate(P001_TESTS.items()):
        pairs = []
        for r in rows:
            key = (float(r.get("robot.max_linear_mps") or 0), float(r.get("robot.max_angular_dps")
                                                                      or 0),
                   float(r.get("sensor.acquisition_hz") or 0))
            if key != (v, w, hz):
                continue
            for fr in r["_frames"][1:]:
                if fr["decision"] in ("accepted", "rejected", "forced") and \
                        float(fr["iterations"]) > 0:
                    pairs.append(float(fr["points_used"]) * float(fr["iterations"]))
        if pairs:
            out.append(("%s: %d registrations, %.3g pairs each" % (test, len(pairs),
                                                                    sum(pairs) / len(pairs)),
                        P001_ICP_S[k], sum(pairs) / len(pairs)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("paper", choices=["paper000", "paper001"])
    ap.add_argument("base", help="a clock model of a calibrated machine (rgbdlab calibrate)")
    ap.add_argument("sweep", help="the sweep folder whose frames give the work")
    ap.add_argument("-o", "--output", required=True)
    ap.add_argument("--name", help="the preset's name (default: the output file's stem)")
    args = ap.parse_args()
    base = read_base(args.base)
    rows = paper000_rows(args.sweep) if args.paper == "paper000" else paper001_rows(args.sweep)
    if not rows:
        sys.exit("fit_paper_preset.py: %s: no runs to fit on" % args.sweep)
    unit_s = float(base["searched_pair_ns"]) * 1e-9
    w = [pairs * unit_s for _, _, pairs in rows]
    alpha = sum(t * wi for (_, t, _), wi in zip(rows, w)) / sum(wi * wi for wi in w)
    residuals = [t - alpha * wi for (_, t, _), wi in zip(rows, w)]
    rms = math.sqrt(sum(r * r for r in residuals) / len(residuals))
    mean_t = sum(t for _, t, _ in rows) / len(rows)
    ss_tot = sum((t - mean_t) ** 2 for _, t, _ in rows)
    r2 = 1.0 - sum(r * r for r in residuals) / ss_tot if ss_tot > 0 else 0.0
    lines = ["%s: paper %.3g s, modelled %.3g s" % (label, t, alpha * wi)
             for (label, t, _), wi in zip(rows, w)]
    table = "Table I" if args.paper == "paper000" else "Table 5.14 (ICP)"
    fitted_to = ("%s of %s: every unit cost of %s (%s) times alpha = %.4g, fitted by least "
                 "squares to the paper's registration times from the searched pairs of its ICP "
                 "(%s); RMS residual %.3g s" % (
                     table, args.paper, os.path.basename(args.base), base.get("name"), alpha,
                     "; ".join(lines), rms))
    print(fitted_to)
    name = args.name or stem(args.output)
    out = ["name: %s" % json.dumps(name), "fitted_to: %s" % json.dumps(fitted_to)]
    for c in COSTS:
        out.append("%s: %.6g" % (c, float(base[c]) * alpha))
    out += ["fit:", "  frames: %d" % len(rows), "  mean_ms: %.6g" % (1000 * mean_t), "  rms_residual_ms: %.6g" % (1000 * rms),
        "  max_residual_ms: %.6g" % (1000 * max(abs(r) for r in residuals)), "  r2: %.4g" % r2]
    with open(args.output, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
