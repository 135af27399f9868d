#!/usr/bin/env python3
"""Paper tables beside the papers' numbers, for the studies in evaluation/studies/paper*.yaml.

    python3 reports/paper_tables.py SWEEP_DIR [-o TABLES.md]

prints (or writes) markdown tables that put a sweep's results beside the numbers typed in from
the paper texts in /work/shared/papers/ (paper000 Table I and II, the experiment III claims;
paper001 Tables 5.2, 5.3, 5.4, 5.5, 5.10, 5.13, 5.14; paper003's claim, which has no numbers).
make_report.py may import it and call `sections(name, ok_rows)` (rows as make_report.load_sweep
returns them: dicts of the runs table with "_dir" = the run folder); it returns a list of
markdown lines, empty for a study it does not know. Only the standard library is used.
"""

import argparse
import csv
import json
import math
import os
import sqlite3
import sys

# ---------------------------------------------------------------------------------------------
# the papers' numbers (typed in from the texts)

# Paper 000, Table I: registration time [s], iterations, percentage error [%].
P000_TABLE_I = {
    "rgbd_icp_raw": ("original point cloud", 72.14, 29, 1.4085),
    "rgbd_icp_random": ("after random filter", 66.39, 26, 1.3002),
    "rgbd_icp_bionic": ("after bionic filter", 53.04, 21, 1.1079),
}
# Paper 000, Table II: integrity and articulation per scanning speed [deg/s].
P000_TABLE_II = {
    "rgbd_icp_raw": {45: ("< 50 %", "average"), 30: ("70 %", "average"), 15: ("> 95 %", "average")},
    "rgbd_icp_random": {45: ("> 50 %", "good"), 30: ("80 %", "good"), 15: ("> 95 %", "good")},
    "rgbd_icp_bionic": {45: ("> 50 %", "distinction"), 30: ("90 %", "distinction"),
                        15: ("> 95 %", "distinction")},
}
# Paper 000, experiment III (section III.D, Fig. 13; no table): how RGBD SLAM ran round the lab
# with each ICP input.
P000_GLOBAL = {
    "raw": ("original point cloud", "often jumps out and interrupts mapping"),
    "random": ("after random filter", "often jumps out and interrupts mapping"),
    "bionic": ("after bionic filter", "runs smoothly"),
}
# Paper 001, Table 5.1: T -> (v_Rovmax m/s, v_Rotmax deg/s, f_Acq fps).
P001_TESTS = {"T1": (0.1, 20, 1), "T2": (0.2, 20, 1), "T3": (0.1, 40, 1), "T4": (0.2, 40, 1),
              "T5": (0.1, 20, 2), "T6": (0.2, 20, 2), "T7": (0.1, 40, 2), "T8": (0.2, 40, 2)}
# Tables 5.4 (SAC-IA + ICP) and 5.5 (ICP only): accepted / rejected / forced [%], T1..T8.
P001_DECISIONS = {
    "3dlm_sacia_icp": {"accepted": [78.4, 51.7, 75.1, 50.4, 89.0, 78.8, 86.0, 75.8],
                       "rejected": [16.6, 36.7, 19.6, 37.6, 8.3, 16.2, 10.9, 18.6],
                       "forced": [5.0, 11.7, 5.3, 12.0, 2.7, 5.0, 3.1, 5.5]},
    "3dlm_icp": {"accepted": [74.3, 36.7, 65.3, 39.3, 86.1, 67.2, 83.6, 67.4],
                 "rejected": [19.9, 48.3, 26.7, 46.2, 10.6, 24.9, 13.1, 25.0],
                 "forced": [5.8, 15.0, 8.0, 14.5, 3.3, 7.9, 3.3, 7.6]},
}
# Table 5.2 (straight motion, sigma = 6 m - delta) and Table 5.3 (turning by tau): the paper's
# estimated overlap of consecutive clouds [%], T1..T8.
P001_OVERLAP = {"straight": [98.3, 96.7, 98.3, 96.7, 99.2, 98.3, 99.2, 98.3],
                "turn": [64.3, 64.3, 32.5, 32.5, 81.1, 81.1, 64.3, 64.3]}
# Table 5.13: instantaneous linear speed v_Rovi, mean / std [mm/s] and share above v_Rovmax / 2
# [%]; Table 5.10: instantaneous rotational speed v_Roti, mean / std [deg/s] and share above
# 10 deg/s [%]; T1..T8.
P001_LINEAR = {"mean": [69.7, 129.6, 74.2, 133.8, 69.8, 128.8, 74.5, 134.1],
               "std": [39.3, 83.0, 36.6, 80.7, 39.1, 82.9, 36.5, 80.7],
               "above": [63.6, 58.7, 69.0, 60.5, 63.6, 58.3, 69.0, 61.2]}
P001_ANGULAR = {"mean": [1.3, 2.3, 2.1, 3.4, 1.3, 2.3, 2.0, 3.6],
                "std": [2.5, 3.2, 4.4, 5.8, 2.6, 3.4, 4.2, 6.0],
                "above": [2.9, 5.0, 4.9, 10.1, 2.7, 0.4, 4.9, 10.5]}
# Table 5.14: registration time mean / std [s], T1..T8.
P001_TIME = {
    "3dlm_icp": ([1.18, 0.76, 1.15, 0.78, 1.60, 1.16, 1.68, 1.26],
                 [0.61, 0.56, 0.80, 0.58, 0.80, 0.73, 1.01, 1.03]),
    "3dlm_sacia_icp": ([3.22, 4.32, 4.11, 4.47, 2.89, 3.20, 3.78, 3.35],
                       [2.94, 3.27, 3.66, 3.58, 1.95, 2.58, 3.27, 3.05]),
}

# ---------------------------------------------------------------------------------------------
# helpers


def stem(path):
    return os.path.splitext(os.path.basename(path or ""))[0]


def num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def fmt(v, digits=3):
    if v is None:
        return "n/a"
    return "%.*g" % (digits, v)


def mean_std(values):
    values = [v for v in values if v is not None]
    if not values:
        return None, None
    m = sum(values) / len(values)
    s = math.sqrt(sum((v - m) ** 2 for v in values) / len(values)) if len(values) > 1 else 0.0
    return m, s


def ms(values, digits=3):
    m, s = mean_std(values)
    if m is None:
        return "n/a"
    return fmt(m, digits) if len(values) < 2 else "%s ± %s" % (fmt(m, digits), fmt(s, 2))


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return out + [""]


def frames(row):
    path = os.path.join(row.get("_dir", ""), "result", "frames.csv")
    if not os.path.isfile(path):
        return []
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def read_tum(path):
    poses = []
    if not os.path.isfile(path):
        return poses
    with open(path) as f:
        for line in f:
            p = line.split()
            if len(p) >= 8 and not p[0].startswith("#"):
                poses.append([float(x) for x in p[:8]])
    return poses


def pose_matrix(p):
    x, y, z, w = p[4:8]
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
         [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
         [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]
    return r, list(p[1:4])


def relative(a, b):
    """a^-1 b for (R, t) pairs."""
    ra, ta = a
    rb, tb = b
    rat = [[ra[j][i] for j in range(3)] for i in range(3)]
    r = [[sum(rat[i][k] * rb[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    d = [tb[i] - ta[i] for i in range(3)]
    t = [sum(rat[i][k] * d[k] for k in range(3)) for i in range(3)]
    return r, t


def angle_deg(r):
    c = max(-1.0, min(1.0, (r[0][0] + r[1][1] + r[2][2] - 1) / 2))
    return math.degrees(math.acos(c))


def pair_error(row):
    """Paper 000 experiment I: (true rotation deg, rotation error deg, translation error m) of
    the second frame relative to the first, from groundtruth.txt and trajectory.txt."""
    gt = read_tum(os.path.join(row.get("_dir", ""), "dataset", "groundtruth.txt"))
    est = read_tum(os.path.join(row.get("_dir", ""), "result", "trajectory.txt"))
    if len(gt) < 2 or len(est) < 2:
        return None, None, None
    g = relative(pose_matrix(gt[0]), pose_matrix(gt[1]))
    e = relative(pose_matrix(est[0]), pose_matrix(est[1]))
    err = relative(g, e)
    return angle_deg(g[0]), angle_deg(err[0]), math.sqrt(sum(v * v for v in err[1]))


def dataset_speed(row):
    """The "speed" object of the run's dataset/meta.json (instantaneous body speeds), or {}."""
    path = os.path.join(row.get("_dir", ""), "dataset", "meta.json")
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            speed = json.load(f).get("speed")
    except (OSError, ValueError):
        return {}
    return speed if isinstance(speed, dict) else {}


def scaled(values, factor):
    return [None if v is None else v * factor for v in values]


def matrix_value(row, key):
    for k in (key, "scenario." + key):
        if k in row and row[k] is not None:
            return num(row[k])
    return None


# ---------------------------------------------------------------------------------------------
# the studies


def paper000_static(rows):
    out = ["## Paper 000, Table I beside this study", "",
           "Paper: registration time, iterations and percentage error of the two-frame ICP. Here: "
           "the second frame's processing time and ICP iterations from `frames.csv`, and the "
           "relative-pose error of the pair against the truth (the paper does not define its "
           "percentage error; here it is the rotation error as a percentage of the true rotation). "
           "Mean ± std over seeds; times from a loaded 2-core machine.", ""]
    body = []
    for pipe, (label, p_time, p_iter, p_err) in P000_TABLE_I.items():
        sel = [r for r in rows if stem(r.get("pipeline")) == pipe]
        if not sel:
            continue
        times, iters, pct, rot, trans, used = [], [], [], [], [], []
        for r in sel:
            fr = frames(r)
            if len(fr) >= 2:
                times.append(num(fr[1].get("time_ms")) and num(fr[1].get("time_ms")) / 1000.0)
                iters.append(num(fr[1].get("iterations")))
                used.append(num(fr[1].get("points_used")))
            true_deg, rot_err, t_err = pair_error(r)
            if true_deg:
                pct.append(100.0 * rot_err / true_deg)
                rot.append(rot_err)
                trans.append(t_err * 1000.0)
        body.append([label + " (`%s`)" % pipe, len(sel), "%s (%s)" % (ms(times), p_time),
                     "%s (%s)" % (ms(iters), p_iter), "%s (%s)" % (ms(pct), p_err),
                     ms(rot), ms(trans), ms(used, 5)])
    if not body:
        return []
    out += table(["ICP input", "n", "time [s] (paper)", "iterations (paper)",
                  "rotation error [%] (paper: percentage error)", "rotation error [deg]",
                  "translation error [mm]", "points used"], body)
    return out


def paper000_turntable(rows):
    out = ["## Paper 000, Table II beside this study", "",
           "Paper: integrity and articulation of the 90 deg crosswise scan. Here: `integrity` "
           "(map recall of the observed surface), map precision as the stand-in for articulation, "
           "and the frames dropped in real time. Paper values in brackets. The runs are real time "
           "on the clock the study names (with `clock: modelled` each frame costs its counted "
           "work at the clock model's unit costs, so the same frames are kept on any machine; on "
           "the wall clock they depend on the machine's speed and load).", ""]
    body = []
    for pipe, speeds in P000_TABLE_II.items():
        for rate in (45, 30, 15):
            sel = [r for r in rows if stem(r.get("pipeline")) == pipe
                   and stem(r.get("scenario")).endswith("_%d" % rate)]
            if not sel:
                continue
            p_int, p_art = speeds[rate]
            integ = [num(r.get("integrity")) for r in sel]
            integ = [100 * v for v in integ if v is not None]
            processed = [sum(1 for f in frames(r) if f.get("decision") != "dropped") for r in sel]
            body.append([pipe, rate, "%s (%s)" % (ms(integ), p_int),
                         "%s (%s)" % (ms([num(r.get("map_precision")) for r in sel]), p_art),
                         ms([num(r.get("decisions_dropped_pct")) for r in sel]), ms(processed),
                         ms([num(r.get("timing_frame_ms_mean")) / 1000.0 for r in sel
                             if num(r.get("timing_frame_ms_mean")) is not None]),
                         ms([num(r.get("ate_rmse_m")) for r in sel])])
    if not body:
        return []
    out += table(["pipeline", "deg/s", "integrity [%] (paper)", "precision (paper: articulation)",
                  "dropped [%]", "frames processed", "frame time [s]", "ATE RMSE [m]"], body)
    return out


def loop_counts(row):
    """(accepted, rejected, false) loop closures of a run: results.sqlite's loop_closures_*
    columns, else metrics.json's "loop_closures"; None without a back end (null there)."""
    if num(row.get("loop_closures_accepted")) is not None:
        return tuple(num(row.get("loop_closures_" + k)) for k in ("accepted", "rejected", "false"))
    for rel in ("result/metrics.json", "metrics.json"):
        path = os.path.join(row.get("_dir", ""), rel)
        if os.path.isfile(path):
            try:
                with open(path) as f:
                    lc = json.load(f).get("loop_closures")
            except (OSError, ValueError, AttributeError):
                return None
            if isinstance(lc, dict) and num(lc.get("accepted")) is not None:
                return tuple(num(lc.get(k)) for k in ("accepted", "rejected", "false"))
            return None
    return None


def paper000_global(rows):
    out = ["## Paper 000, experiment III (Fig. 13) beside this study", "",
           "Paper: the robot circles the 10.5 m x 6 m lab at about 0.2 m/s; with the original and "
           "the randomly sampled cloud RGBD SLAM \"often jumps out and interrupts mapping\", with "
           "the bionic filter it \"runs smoothly\" (no numbers given). Here, for each ICP input, "
           "the front end alone (`rgbd_icp_*`) and with the back end (`rgbd_slam_*`): the frames "
           "the front end rejected, forced or dropped (tracking trouble: the nearest measure of "
           "\"jumps out\"), the ATE, the integrity and, with the back end, the loop closures "
           "accepted (false by the truth). Mean ± std over seeds.", ""]
    body = []
    for filt, (label, claim) in P000_GLOBAL.items():
        for pipe, back in (("rgbd_icp_" + filt, "no"), ("rgbd_slam_" + filt, "yes")):
            sel = [r for r in rows if stem(r.get("pipeline")) == pipe]
            if not sel:
                continue
            counts = [loop_counts(r) for r in sel]
            closures = "n/a"
            if any(c is not None for c in counts):
                acc = [c[0] for c in counts if c is not None]
                false = [c[2] for c in counts if c is not None]
                closures = "%s (%s)" % (ms(acc), ms(false))
            body.append(["%s (`%s`)" % (label, pipe), claim, back, len(sel)] +
                        [ms([num(r.get("decisions_%s_pct" % k)) for r in sel])
                         for k in ("rejected", "forced", "dropped")] +
                        [ms([num(r.get("ate_rmse_m")) for r in sel]),
                         ms([num(r.get("integrity")) for r in sel]), closures])
    if not body:
        return []
    out += table(["ICP input", "paper", "back end", "n", "rejected [%]", "forced [%]",
                  "dropped [%]", "ATE RMSE [m]", "integrity", "closures accepted (false)"], body)
    return out


def paper001_3dlm(rows):
    out = ["## Paper 001, Tables 5.4, 5.5 and 5.14 beside this study", "",
           "Accepted / rejected / forced clouds [%] and mean ± std registration time per test "
           "T1..T8 (Table 5.1); paper values in brackets (Table 5.4 SAC-IA + ICP, Table 5.5 ICP "
           "only, Table 5.14 times). Times here are whole-frame times from a loaded 2-core "
           "machine. ATE RMSE and map accuracy (mean distance of the map points to the true "
           "surface) have no paper counterpart.", ""]
    body = []
    motion = []
    for pipe in ("3dlm_icp", "3dlm_sacia_icp"):
        for i, (t, (v, w, f)) in enumerate(P001_TESTS.items()):
            sel = [r for r in rows if stem(r.get("pipeline")) == pipe
                   and matrix_value(r, "robot.max_linear_mps") == v
                   and matrix_value(r, "robot.max_angular_dps") == w
                   and matrix_value(r, "sensor.acquisition_hz") == f]
            if not sel:
                continue
            d = P001_DECISIONS[pipe]
            tm, ts = P001_TIME[pipe]
            cells = [pipe, t, len(sel)]
            for k in ("accepted", "rejected", "forced"):
                cells.append("%s (%s)" % (ms([num(r.get("decisions_%s_pct" % k)) for r in sel]),
                                          d[k][i]))
            tmean = [num(r.get("timing_frame_ms_mean")) for r in sel]
            tstd = [num(r.get("timing_frame_ms_std")) for r in sel]
            cells.append("%s (%s)" % (ms([x / 1000 for x in tmean if x is not None]), tm[i]))
            cells.append("%s (%s)" % (ms([x / 1000 for x in tstd if x is not None]), ts[i]))
            cells.append(ms([num(r.get("ate_rmse_m")) for r in sel]))
            cells.append(ms([num(r.get("map_accuracy_mean_m")) for r in sel]))
            body.append(cells)

            # overlap measured from truth, speeds from the dataset's meta.json
            speeds = [dataset_speed(r) for r in sel]
            overlap = scaled([num(r.get("overlap_mean")) for r in sel], 100.0)
            cells = [pipe, t, len(sel),
                     "%s (%s / %s)" % (ms(overlap), P001_OVERLAP["straight"][i],
                                       P001_OVERLAP["turn"][i]),
                     ms(scaled([num(r.get("overlap_min")) for r in sel], 100.0))]
            for key, factor, paper in (("linear_mean_mps", 1000.0, P001_LINEAR["mean"]),
                                       ("linear_std_mps", 1000.0, P001_LINEAR["std"]),
                                       ("linear_above_half_max_pct", 1.0, P001_LINEAR["above"]),
                                       ("angular_mean_dps", 1.0, P001_ANGULAR["mean"]),
                                       ("angular_std_dps", 1.0, P001_ANGULAR["std"]),
                                       ("angular_above_10dps_pct", 1.0, P001_ANGULAR["above"])):
                values = scaled([num(sp.get(key)) for sp in speeds], factor)
                cells.append("%s (%s)" % (ms(values), paper[i]))
            motion.append(cells)
    if not body:
        return []
    out += table(["pipeline", "test", "n", "accepted [%]", "rejected [%]", "forced [%]",
                  "time mean [s]", "time std [s]", "ATE RMSE [m]", "map accuracy [m]"], body)
    out += ["### Overlap and speeds: Tables 5.2, 5.3, 5.10 and 5.13", "",
            "Overlap: the mean share of a processed cloud's truth-depth pixels that the previous "
            "processed cloud also saw (metrics.json `overlap`, measured at the true poses); the "
            "paper estimated it on paper for straight motion (Table 5.2) and for turning at "
            "v_Rotmax (Table 5.3), both in brackets as (straight / turn). Speeds: the "
            "instantaneous linear (Table 5.13, share above v_Rovmax / 2) and rotational "
            "(Table 5.10, share above 10 deg/s) speeds of the robot, from the dataset's "
            "meta.json; paper values in brackets.", ""]
    out += table(["pipeline", "test", "n", "overlap mean [%] (paper: straight / turn)",
                  "overlap min [%]", "v_lin mean [mm/s]", "v_lin std [mm/s]",
                  "v_lin > v_max/2 [%]", "v_rot mean [deg/s]", "v_rot std [deg/s]",
                  "v_rot > 10 deg/s [%]"], motion)
    return out


P003_PIPELINES = (("rgbd_icp_raw", "vision alone (front end, no filter)"),
                  ("ekf_odometry", "EKF, wheel odometry alone"),
                  ("ekf_vo", "EKF, vision with the motion model"),
                  ("ekf_fused", "EKF, wheels and vision (the paper's system)"))


def bounds(row, key):
    """The 95 % bounds list that results.sqlite keeps as JSON text, as 'lo..hi'."""
    try:
        lo, hi = json.loads(row.get(key) or "null")
    except (TypeError, ValueError):
        return "n/a"
    return "%s..%s" % (fmt(lo), fmt(hi))


def claim_verdict(fused, odometry, vision):
    """The verdict on "fused beats odometry alone (and vision alone)", with the reason the
    three mean ATEs show."""
    if fused < odometry and fused < vision:
        return "reproduced (better than both)"
    if fused >= odometry and vision >= odometry:
        where = "worse than both" if fused >= vision else "between the two"
        return ("not reproduced: here the front end alone drifts more than the wheels, and the "
                "filter, which takes each visual pose at its stated sigma, lands %s" % where)
    if fused >= odometry:
        return "not reproduced: worse than the wheels alone, although vision alone is better"
    return "partly: better than the wheels alone, not than vision alone"


def paper003_ekf(rows):
    out = ["## Paper 003 beside this study", "",
           "Paper: fusing the coordinated-turn motion model with the Kinect gives a more accurate "
           "pose than odometry alone, and makes the system far less dependent on a stream of "
           "re-detectable landmarks (no numbers given). Per scene, mean ± std over seeds; NEES of "
           "the 6-dof pose against the truth (consistent: inside the bounds, 6 on average), NIS "
           "per degree of freedom over every update (consistent: about 1); vision failed = share "
           "of frames whose visual pose the front end could not make.", ""]
    scenes = []
    for r in rows:
        if stem(r.get("scenario")) not in scenes:
            scenes.append(stem(r.get("scenario")))
    verdicts, ates = [], {}
    for scene in scenes:
        body, ate = [], {}
        ates[scene] = ate
        for pipe, label in P003_PIPELINES:
            sel = [r for r in rows
                   if stem(r.get("scenario")) == scene and stem(r.get("pipeline")) == pipe]
            if not sel:
                continue
            ate[pipe] = mean_std([num(r.get("ate_rmse_m")) for r in sel])[0]
            fused = pipe.startswith("ekf")
            failed = [None if num(r.get("fusion_visual_share")) is None
                      else 100.0 * (1.0 - num(r.get("fusion_visual_share"))) for r in sel]
            body.append(["%s (`%s`)" % (label, pipe), len(sel),
                         ms([num(r.get("ate_rmse_m")) for r in sel]),
                         ms([num(r.get("rpe_trans_rmse_m")) for r in sel]),
                         ms([num(r.get("fusion_nees_mean")) for r in sel]) if fused else "n/a",
                         bounds(sel[0], "fusion_nees_bounds") if fused else "n/a",
                         ms([num(r.get("fusion_nis_mean")) for r in sel]) if fused else "n/a",
                         ms(failed) if pipe in ("ekf_vo", "ekf_fused") else "n/a"])
        out += ["### `%s`" % scene, ""]
        out += table(["pipeline", "n", "ATE RMSE [m]", "RPE 1 s [m]", "NEES mean", "NEES bounds",
                      "NIS / dof", "vision failed [%]"], body)
        f, o, v = ate.get("ekf_fused"), ate.get("ekf_odometry"), ate.get("rgbd_icp_raw")
        if None not in (f, o, v):
            verdicts.append("- `%s`: the fused EKF's ATE %s m against odometry alone %s m and "
                            "vision alone %s m: %s." % (scene, fmt(f), fmt(o), fmt(v),
                                                        claim_verdict(f, o, v)))
    # landmarks scarce: the blank corridor against the textured one
    textured, blank = ates.get("corridor_3dlm", {}), ates.get("corridor_3dlm_blank", {})
    if textured.get("ekf_fused") is not None and blank.get("ekf_fused") is not None:
        ratio = blank["ekf_fused"] / textured["ekf_fused"]
        vision = ("vision alone %s m there against %s m" % (fmt(blank.get("rgbd_icp_raw")),
                                                           fmt(textured.get("rgbd_icp_raw")))
                  if None not in (blank.get("rgbd_icp_raw"), textured.get("rgbd_icp_raw")) else "")
        verdicts.append("- landmarks scarce (`corridor_3dlm_blank` against `corridor_3dlm`): the "
                        "fused EKF's ATE is %.2fx its value in the textured corridor (%s): %s." % (
                            ratio, vision,
                            "reproduced (within twice)" if ratio <= 2.0 else
                            "not reproduced (more than twice)"))
    if verdicts:
        out += ["### The paper's claim, scene by scene", ""] + verdicts + [""]
    return out


STUDIES = {"paper000_static": paper000_static, "lab_desk_pair_filters": paper000_static,
           "paper000_turntable": paper000_turntable, "paper001_3dlm": paper001_3dlm,
           "paper000_global": paper000_global, "paper003_ekf": paper003_ekf}


def test_name(name, row):
    """The paper's name of a run's test (paper 001: T1..T8 from its matrix values), or None."""
    if name != "paper001_3dlm":
        return None
    values = tuple(matrix_value(row, k) for k in
                   ("robot.max_linear_mps", "robot.max_angular_dps", "sensor.acquisition_hz"))
    for test, point in P001_TESTS.items():
        if all(v is not None and abs(v - p) < 1e-9 for v, p in zip(values, point)):
            return test
    return None


def sections(name, ok_rows):
    """Markdown lines for the study `name` (empty when it is not one of the papers' studies)."""
    fn = STUDIES.get(name)
    return fn(ok_rows) if fn else []


def load_sweep(sweep_dir):
    db = sqlite3.connect("file:" + os.path.join(sweep_dir, "results.sqlite") + "?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    meta = {r["key"]: r["value"] for r in db.execute("SELECT key, value FROM sweep")}
    rows = [dict(r) for r in db.execute("SELECT * FROM runs ORDER BY run_index, run_id")]
    db.close()
    for row in rows:
        row["_dir"] = os.path.join(sweep_dir, "runs", row["run_id"])
    return meta.get("name") or os.path.basename(os.path.normpath(sweep_dir)), rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sweep", help="sweep folder (results.sqlite)")
    ap.add_argument("-o", "--output", help="markdown file to write (default: stdout)")
    args = ap.parse_args()
    if not os.path.isfile(os.path.join(args.sweep, "results.sqlite")):
        sys.exit("paper_tables.py: %s: no results.sqlite" % args.sweep)
    name, rows = load_sweep(args.sweep)
    lines = sections(name, [r for r in rows if r.get("status") == "ok"])
    if not lines:
        sys.exit("paper_tables.py: %s: study %s has no paper table" % (args.sweep, json.dumps(name)))
    text = "\n".join(lines) + "\n"
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
