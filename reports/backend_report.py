#!/usr/bin/env python3
"""The back end's section of a report: loop closures per run (result/loops.csv, metrics.json
"loop_closures"), each back-end run against its front-end twin, the top views before and after
closing and the position error over time. make_report.py calls backend_section() for sweeps
with back-end runs."""

import csv
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from report_io import (  # noqa: E402
    find_metrics,
    run_file,
    read_tum,
    read_frames,
    number,
    fmt,
    umeyama_se3,
    quat_to_matrix,
    associate,
    short,
    MAX_TABLE_ROWS,
    nearest,
    fmt_count,
    change,
    direction,
    SAME_REL,
)

# ---------------------------------------------------------------------------------------------
# the back end: loop closures (result/loops.csv, metrics.json "loop_closures")

# an accepted closure the truth contradicts by more than this is drawn as false (the defaults of
# evaluate's loop_closures check, which counts metrics.json's "false")
LOOP_FALSE_TRANSLATION_M = 0.10
LOOP_FALSE_ROTATION_DEG = 5.0
MAX_LOOP_PANELS = 6


def read_loops(path):
    """result/loops.csv as a list of dicts (stamps, frames, the pose as numbers, verdict and
    reason); rows that do not parse are left out. None when the file is missing or unreadable."""
    if not path or not os.path.isfile(path):
        return None
    out = []
    try:
        with open(path) as f:
            for rec in csv.DictReader(line for line in f if not line.startswith("#")):
                try:
                    row = {k: float(rec[k]) for k in ("from_timestamp", "to_timestamp", "tx", "ty",
                                                      "tz", "qx", "qy", "qz", "qw")}
                except (KeyError, TypeError, ValueError):
                    continue
                row["verdict"] = (rec.get("verdict") or "").strip()
                row["reason"] = (rec.get("reason") or "").strip()
                for k in ("from_frame", "to_frame", "feature_inliers"):
                    row[k] = number(rec.get(k))
                out.append(row)
    except (OSError, csv.Error, UnicodeDecodeError):
        return None
    return out


def run_metrics_json(row):
    """The run's metrics.json as a dict ({} when missing or unreadable), read once."""
    if "_metrics_json" not in row:
        data = {}
        path = find_metrics(row["_dir"])
        if path:
            try:
                with open(path) as f:
                    data = json.load(f)
            except (OSError, ValueError):
                data = {}
        row["_metrics_json"] = data if isinstance(data, dict) else {}
    return row["_metrics_json"]


def run_loops(row):
    """The run's loops.csv rows (read_loops), read once."""
    if "_loops" not in row:
        row["_loops"] = read_loops(run_file(row, "result/loops.csv", "loops.csv"))
    return row["_loops"]


def loop_counts(row):
    """(accepted, rejected, false) of a run's back end, from results.sqlite's loop_closures_*
    columns or else metrics.json's "loop_closures" (false may be None: no truth for them); counted
    from loops.csv when neither has them (false None); None for a run without a back end."""
    def as_int(v):
        v = number(v)
        return None if v is None else int(v)

    if as_int(row.get("loop_closures_accepted")) is not None:
        return (as_int(row.get("loop_closures_accepted")),
                as_int(row.get("loop_closures_rejected")), as_int(row.get("loop_closures_false")))
    lc = run_metrics_json(row).get("loop_closures")
    if isinstance(lc, dict) and as_int(lc.get("accepted")) is not None:
        return as_int(lc.get("accepted")), as_int(lc.get("rejected")), as_int(lc.get("false"))
    loops = run_loops(row)
    if loops is not None:
        acc = sum(1 for lp in loops if lp["verdict"] == "accepted")
        return acc, len(loops) - acc, None
    return None


def backend_enabled(row):
    """Whether result/pipeline.yaml says `backend: enabled: true` (None: no such file or key)."""
    if "_backend_enabled" not in row:
        enabled = None
        path = run_file(row, "result/pipeline.yaml", "pipeline.yaml")
        try:
            with open(path or "") as f:
                block = False
                for line in f:
                    text = line.split("#", 1)[0].rstrip()
                    if not text:
                        continue
                    if not text[0].isspace():
                        block = text.strip() == "backend:"
                    elif block and text.strip().startswith("enabled:"):
                        enabled = text.split(":", 1)[1].strip().lower() == "true"
                        break
        except OSError:
            enabled = None
        row["_backend_enabled"] = enabled
    return row["_backend_enabled"]


def has_backend(row):
    """A run with a back end: it has loop closure counts, or its pipeline.yaml enables one."""
    return loop_counts(row) is not None or backend_enabled(row) is True


def frame_time_mean(row):
    """Mean time_ms of the processed frames (not dropped or skipped) of result/frames.csv."""
    if "_frame_ms" not in row:
        path = run_file(row, "result/frames.csv", "frames.csv")
        t = []
        if path:
            try:
                t = [number(f.get("time_ms")) for f in read_frames(path)
                     if f.get("decision") not in ("dropped", "skipped")]
            except (OSError, csv.Error):
                t = []
        t = [x for x in t if x is not None]
        row["_frame_ms"] = float(np.mean(t)) if t else None
    return row["_frame_ms"]


def frontend_stem(stem):
    """The pipeline that is the same front end without the back end: rgbd_slam_X -> rgbd_icp_X."""
    return stem.replace("slam", "icp")


def filter_label(stem):
    """What distinguishes the pair in the study: the input filter, rgbd_slam_X -> X."""
    for prefix in ("rgbd_slam_", "rgbd_icp_"):
        if stem.startswith(prefix) and len(stem) > len(prefix):
            return stem[len(prefix):]
    return stem


def backend_pairs(ok, keys):
    """(front-end run or None, back-end run) for each back-end run: the front-end run is the run
    without a back end at the same scenario, matrix point and seed whose pipeline is
    frontend_stem() of the back-end one."""
    def point(r):
        return (r.get("scenario"), str(r.get("seed"))) + tuple(str(r.get(k)) for k in keys)

    pairs = []
    for b in ok:
        if not has_backend(b):
            continue
        want = frontend_stem(short(b.get("pipeline")))
        match = [r for r in ok if r is not b and not has_backend(r) and point(r) == point(b)
                 and short(r.get("pipeline")) == want]
        pairs.append((match[0] if match else None, b))
    return pairs


def pair_label(front, back, pairs, keys):
    """The filter, plus whatever else tells the pairs apart (scenario, swept keys, seed)."""
    label = filter_label(short(back.get("pipeline")))
    extra = []
    if len(set(b.get("scenario") for _, b in pairs)) > 1:
        extra.append(short(back.get("scenario")))
    for k in keys:
        if len(set(str(b.get(k)) for _, b in pairs)) > 1:
            extra.append("%s=%s" % (k.split(".")[-1], fmt(back.get(k))))
    if len(set(str(b.get("seed")) for _, b in pairs)) > 1:
        extra.append("seed %s" % fmt(back.get("seed")))
    return label + (" (" + ", ".join(extra) + ")" if extra else "")


def aligned_trajectory(row, t_gt, p_gt):
    """(stamps, positions aligned to the truth as ATE does, the alignment (R, t)) of the run's
    trajectory.txt; None when it is missing or has fewer than three poses paired with the truth."""
    path = run_file(row, "result/trajectory.txt", "trajectory.txt")
    if not path:
        return None
    t_est, p_est, q_est = read_tum(path)
    pairs = associate(t_est, t_gt)
    if len(pairs) < 3:
        return None
    i, j = np.array(pairs).T
    rot, trans = umeyama_se3(p_est[i], p_gt[j])
    return t_est, p_est @ rot.T + trans, q_est


def closure_error(loop, t_gt, p_gt, q_gt):
    """(translation error [m], rotation error [deg]) of a closure's estimate against the true
    relative pose of its two keyframes (groundtruth.txt), or None without truth for them."""
    a, b = nearest(t_gt, loop["from_timestamp"]), nearest(t_gt, loop["to_timestamp"])
    if a is None or b is None:
        return None
    ra, rb = quat_to_matrix(q_gt[a]), quat_to_matrix(q_gt[b])
    r_true, t_true = ra.T @ rb, ra.T @ (p_gt[b] - p_gt[a])
    r_est = quat_to_matrix(np.array([loop["qx"], loop["qy"], loop["qz"], loop["qw"]]))
    t_est = np.array([loop["tx"], loop["ty"], loop["tz"]])
    # E = T_true^-1 T_est
    r_err, t_err = r_true.T @ r_est, r_true.T @ (t_est - t_true)
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(r_err) - 1) / 2))))
    return float(np.linalg.norm(t_err)), angle


def rejection_reasons(loops):
    """'reason n, ...' of the rejected closures, numbers in the reasons replaced by N."""
    counts = {}
    for lp in loops:
        if lp["verdict"] != "accepted":
            reason = re.sub(r"[-+]?\d+(\.\d+)?([eE][-+]?\d+)?", "N", lp["reason"] or "?")
            counts[reason] = counts.get(reason, 0) + 1
    return ", ".join('"%s" %d' % kv for kv in sorted(counts.items(), key=lambda x: (-x[1], x[0])))


def backend_sentences(pairs, keys):
    """What the back end did, pair by pair and over all pairs, from the numbers."""
    out = []
    ate_better, ate_worse, ate_same, deltas, time_rel = [], [], [], [], []
    total_acc = total_false = 0
    unknown_false = False
    for front, back in pairs:
        label = pair_label(front, back, pairs, keys)
        counts = loop_counts(back)
        acc, rej, false = counts or (None, None, None)
        tried = (acc or 0) + (rej or 0)
        if counts is None:
            s = ("%s: the back end (`%s`) left no loop closure counts (no readable loops.csv, "
                 "metrics.json loop_closures null)" % (label, short(back.get("pipeline"))))
        else:
            s = "%s: the back end (`%s`) tried %d loop closure%s and accepted %d" % (
                label, short(back.get("pipeline")), tried, "" if tried == 1 else "s", acc or 0)
        if acc:
            s += (", of which the truth contradicts none" if false == 0 else
                  ", of which %d %s false (the truth contradicts %s)" % (
                      false, "is" if false == 1 else "are", "it" if false == 1 else "them")
                  if false is not None else " (no truth to check them against)")
        total_acc += acc or 0
        total_false += false or 0
        unknown_false = unknown_false or (bool(acc) and false is None)
        loops = run_loops(back)
        if loops is not None and rej:
            s += "; the rejections by reason: " + rejection_reasons(loops)
        elif loops is None and counts is not None:
            s += "; no readable result/loops.csv"
        if front is None:
            out.append(s + "; there is no front-end-only run at the same point to compare with.")
            continue
        a_ate, b_ate = number(front.get("ate_rmse_m")), number(back.get("ate_rmse_m"))
        parts = ["ATE RMSE %s" % change(a_ate, b_ate, " m")]
        for c, name in (("map_precision", "map precision"), ("map_recall", "map recall")):
            if number(front.get(c)) is not None or number(back.get(c)) is not None:
                parts.append("%s %s" % (name, change(number(front.get(c)), number(back.get(c)))))
        fa, fb = frame_time_mean(front), frame_time_mean(back)
        if fa is not None or fb is not None:
            parts.append("mean frame time %s" % change(fa, fb, " ms"))
        if fa and fb is not None:
            time_rel.append((fb - fa) / fa)
        s += ". Against `%s` (front end only): %s" % (short(front.get("pipeline")),
                                                      ", ".join(parts))
        d = direction(a_ate, b_ate, True)
        if d is not None:
            deltas.append((b_ate - a_ate, label, a_ate, b_ate))
            {"better": ate_better, "worse": ate_worse, "about the same": ate_same}[d].append(label)
            word = {"better": "lower", "worse": "higher", "about the same": "about the same"}[d]
            if acc is None:
                s += "; the ATE is %s with the back end" % word
            elif acc == 0 and a_ate == b_ate:
                s += "; with no closure accepted, the ATE is exactly the front end's"
            elif acc == 0 and d == "about the same":
                s += "; with no closure accepted, the ATE stays within %g %% of the front end's" % (
                    100 * SAME_REL)
            elif acc == 0:
                s += "; no closure was accepted, yet the ATE is %s" % word
            else:
                s += "; the ATE is %s with the closures" % word
        out.append(s + ".")

    compared = len(ate_better) + len(ate_worse) + len(ate_same)
    summary = []
    if compared > 1:
        parts = []
        for names, what in ((ate_better, "lowers the ATE RMSE for"),
                            (ate_worse, "raises it for"),
                            (ate_same, "leaves it within %g %% for" % (100 * SAME_REL))):
            if names:
                parts.append("%s %s" % (what, names[0] if len(names) == 1 else
                                        ", ".join(names[:-1]) + " and " + names[-1]))
        summary.append("Over %d front-end / back-end pairs the back end %s." % (
            compared, "; ".join(parts)))
        best = min(deltas)
        if best[0] < 0 and len(ate_better) > 1:
            summary[-1] += " The largest gain is %s's: %s -> %s m." % (
                best[1], fmt(best[2]), fmt(best[3]))
    elif compared == 1:
        _, label, a_ate, b_ate = deltas[0]
        if a_ate == b_ate:
            summary.append("The ATE RMSE is the same with and without the back end (%s m)." %
                           fmt(a_ate))
        else:
            summary.append("With the back end the ATE RMSE is %s: %s." % (
                {"better": "lower", "worse": "higher", "about the same": "about the same"}[
                    direction(a_ate, b_ate, True)], change(a_ate, b_ate, " m")))
    if total_acc:
        summary.append("The back-end runs accepted %d loop closure%s in all; %s." % (
            total_acc, "" if total_acc == 1 else "s",
            "the truth contradicts %d of them" % total_false if total_false else
            "the truth contradicts none of them" if not unknown_false else
            "no truth to check some of them against"))
    else:
        summary.append("No back-end run accepted a loop closure.")
    if time_rel:
        summary.append("The back end changes the mean frame time by %+.1f %% on average (from "
                       "%+.1f to %+.1f %%)." % (100 * float(np.mean(time_rel)), 100 * min(time_rel),
                                               100 * max(time_rel)) if len(time_rel) > 1 else
                       "The back end changes the mean frame time by %+.1f %%." % (
                           100 * time_rel[0]))
        faster = sum(1 for x in time_rel if x < 0)
        if faster:
            summary.append("%s faster per frame although it does its front end's work and "
                           "more: these frame times vary more with the machine's load than with "
                           "the back end's cost." % (
                               "The back-end run is" if len(time_rel) == 1 else
                               "In %d of %d pairs the back-end run is" % (faster, len(time_rel))))
    # which input is best with the back end, when there are several
    with_be = [(number(b.get("ate_rmse_m")), pair_label(f, b, pairs, keys)) for f, b in pairs
               if number(b.get("ate_rmse_m")) is not None]
    if len(with_be) > 1:
        lo, hi = min(with_be), max(with_be)
        summary.append("With the back end the ATE RMSE ranges from %s m (%s) to %s m (%s)." % (
            fmt(lo[0]), lo[1], fmt(hi[0]), hi[1]))
    return summary, out


def backend_table(rep, rows):
    header = ["run", "pipeline", "closures accepted", "rejected", "false", "ATE RMSE [m]",
              "map precision", "map recall", "frame time [ms] (processed, mean)"]
    body = []
    for r in rows[:MAX_TABLE_ROWS]:
        if r.get("status") != "ok":
            continue
        counts = loop_counts(r)
        if counts:
            cells = [fmt_count(v) for v in counts]
        elif has_backend(r):
            cells = ["missing"] * 3  # a back end, but neither loops.csv nor metrics counts
        else:
            cells = ["n/a"] * 3
        body.append([r["run_id"], short(r.get("pipeline"))] + cells + [
                     fmt(number(r.get("ate_rmse_m"))),
                     fmt(number(r.get("map_precision"))), fmt(number(r.get("map_recall"))),
                     fmt(frame_time_mean(r))])
    rep.table(header, body)


def loop_panels(pairs):
    """Pairs to draw: those whose back-end run has a ground truth, at most MAX_LOOP_PANELS."""
    drawn = [(f, b) for f, b in pairs if run_file(b, "dataset/groundtruth.txt")]
    return drawn[:MAX_LOOP_PANELS], len(drawn)


def zoom_box(points, p_gt):
    """(x0, x1, y0, y1) around the closures' keyframe positions when they sit in a small part of
    the path (an inset shows them there), else None."""
    if len(points) == 0 or len(p_gt) < 2:
        return None
    span = max(float(np.ptp(p_gt[:, 0])), float(np.ptp(p_gt[:, 1])), 1e-6)
    lo, hi = points.min(axis=0), points.max(axis=0)
    size = float(max(hi - lo))
    if size > 0.3 * span:
        return None
    half = max(size / 2 * 1.6, 0.06 * span, 0.15)
    cx, cy = (lo + hi) / 2
    return cx - half, cx + half, cy - half, cy + half


def inset_place(ax, curves, box):
    """Axes-fraction rectangle for the inset where the fewest drawn points fall (and away from
    the zoomed box itself)."""
    ax.apply_aspect()
    to_axes = ax.transData + ax.transAxes.inverted()
    pts = np.vstack([np.column_stack([c[0], c[1]]) for c in curves if len(c[0])])
    frac = to_axes.transform(pts)
    corners = to_axes.transform(np.array([[box[0], box[2]], [box[1], box[3]]]))
    w = 0.36
    best = None
    for x0, y0 in ((0.32, 0.32), (0.03, 0.03), (0.61, 0.03), (0.03, 0.61), (0.61, 0.61)):
        inside = np.sum((frac[:, 0] > x0) & (frac[:, 0] < x0 + w) &
                        (frac[:, 1] > y0) & (frac[:, 1] < y0 + w))
        overlap = not (corners[1, 0] < x0 or corners[0, 0] > x0 + w or
                       corners[1, 1] < y0 or corners[0, 1] > y0 + w)
        score = (overlap, inside)
        if best is None or score < best[0]:
            best = (score, [x0, y0, w, w])
    return best[1]


def loop_trajectory_plot(rep, pairs, keys):
    panels, available = loop_panels(pairs)
    if not panels:
        rep.add("No dataset/groundtruth.txt in the back-end runs: no loop closure picture.")
        rep.add()
        return
    cols = min(len(panels), 3)
    nrows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5.4 * cols, 5.4 * nrows), squeeze=False)
    efig, eaxes = plt.subplots(nrows, cols, figsize=(5.4 * cols, 3.0 * nrows), squeeze=False)
    for ax in list(axes.flat[len(panels):]) + list(eaxes.flat[len(panels):]):
        ax.axis("off")
    notes, mismatch = [], []
    for ax, eax, (front, back) in zip(axes.flat, eaxes.flat, panels):
        label = pair_label(front, back, pairs, keys)
        t_gt, p_gt, q_gt = read_tum(run_file(back, "dataset/groundtruth.txt"))
        # what the panel draws, so that an inset can draw it again: (x, y, kwargs)
        curves = [(p_gt[:, 0], p_gt[:, 1], dict(color="k", ls="-", lw=1.6, alpha=0.6,
                                                label="truth (camera)")),
                  (p_gt[:1, 0], p_gt[:1, 1], dict(color="k", ls="", marker="o", ms=5,
                                                  label="start (truth)"))]
        back_traj = None
        # the back end first, so that the dashed front end stays visible where they agree
        for run, style, color, what in ((back, "-", "tab:red", "with back end"),
                                        (front, "--", "tab:blue", "front end only")):
            if run is None:
                continue
            traj = aligned_trajectory(run, t_gt, p_gt)
            if traj is None:
                notes.append("%s: no trajectory.txt with three poses paired with the truth in %s" %
                             (label, run["run_id"]))
                continue
            t_est, p_al, _ = traj
            curves.append((p_al[:, 0], p_al[:, 1], dict(
                color=color, ls=style, lw=1.1, label="%s (%s), ATE %s m" % (
                    what, short(run.get("pipeline")), fmt(number(run.get("ate_rmse_m")))))))
            # position error over time
            pairs_t = associate(t_est, t_gt)
            if pairs_t:
                i, j = np.array(pairs_t).T
                err = np.linalg.norm(p_al[i] - p_gt[j], axis=1)
                eax.plot(t_gt[j], err, style, color=color, lw=1.0, label=what)
            if run is back:
                back_traj = (t_est, p_al)
        loops = run_loops(back)
        accepted = [lp for lp in (loops or []) if lp["verdict"] == "accepted"]
        drawn_true = drawn_false = unplaced = 0
        ends = []
        if loops is None:
            notes.append("%s: no readable loops.csv in %s, closures not drawn" % (
                label, back["run_id"]))
        elif accepted and back_traj is not None:
            t_est, p_al = back_traj
            for lp in accepted:
                a, b = nearest(t_est, lp["from_timestamp"]), nearest(t_est, lp["to_timestamp"])
                if a is None or b is None:
                    unplaced += 1
                    continue
                err = closure_error(lp, t_gt, p_gt, q_gt)
                bad = err is not None and (err[0] > LOOP_FALSE_TRANSLATION_M or
                                           err[1] > LOOP_FALSE_ROTATION_DEG)
                color = "magenta" if bad else "tab:green"
                first = not (drawn_false if bad else drawn_true)
                curves.append((p_al[[a, b], 0], p_al[[a, b], 1], dict(
                    color=color, ls="-", lw=2.0, marker="o", ms=3.5, zorder=6 if bad else 5,
                    label=("accepted closure, false by the truth" if bad else "accepted closure")
                    if first else None)))
                ends += [p_al[a, :2], p_al[b, :2]]
                eax.axvline(lp["to_timestamp"], color=color, lw=0.8, alpha=0.7)
                if bad:
                    drawn_false += 1
                else:
                    drawn_true += 1
            if unplaced:
                notes.append("%s: %d accepted closure%s with a keyframe stamp not in %s's "
                             "trajectory.txt, not drawn" % (label, unplaced,
                                                           "" if unplaced == 1 else "s",
                                                           back["run_id"]))
            counts = loop_counts(back)
            if counts and counts[2] is not None and drawn_false + drawn_true == len(accepted) \
                    and counts[2] != drawn_false:
                mismatch.append("%s: %d drawn as false, metrics.json says %d (its evaluation may "
                                "use other bounds)" % (label, drawn_false, counts[2]))
        for x, y, kw in curves:
            ax.plot(x, y, **kw)
        counts = loop_counts(back)
        if counts:
            ax.set_title("%s: %d closure%s accepted, %d rejected" % (
                label, counts[0] or 0, "" if counts[0] == 1 else "s", counts[1] or 0), fontsize=8)
        else:
            ax.set_title("%s: no loop closure counts" % label, fontsize=8)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
        # the closures enlarged where they sit close together
        box = zoom_box(np.array(ends).reshape(-1, 2), p_gt)
        if box is not None:
            ins = ax.inset_axes(inset_place(ax, curves, box))
            for x, y, kw in curves:
                ins.plot(x, y, **dict(kw, label=None))
            ins.set_xlim(box[0], box[1])
            ins.set_ylim(box[2], box[3])
            ins.set_aspect("equal", adjustable="box")
            ins.tick_params(labelsize=5)
            ins.grid(alpha=0.3)
            ins.set_title("closures, enlarged", fontsize=6)
            ax.indicate_inset_zoom(ins, edgecolor="0.4")
        eax.set_title(label, fontsize=8)
        eax.set_xlabel("time [s]")
        eax.set_ylabel("position error [m]")
        eax.grid(alpha=0.3)
        if eax.get_legend_handles_labels()[0]:
            eax.legend(fontsize=6, loc="upper left")
    rep.figure(fig, "loop_closures.png", "trajectories before and after loop closure, top view")
    rep.add("Position error of each aligned trajectory against the truth over time; the vertical "
            "lines are the times of the newer keyframes of the accepted closures (green, magenta "
            "where the truth contradicts the closure).")
    rep.add()
    rep.figure(efig, "loop_closure_errors.png", "position error over time, before and after loop "
               "closure")
    for line in notes + mismatch:
        rep.add("- " + line + ".")
    if notes or mismatch:
        rep.add()
    if available > len(panels):
        rep.add("(%d more back-end runs not drawn)" % (available - len(panels)))
        rep.add()


def backend_section(rep, rows, ok, keys):
    """The back end's section, for sweeps with back-end runs."""
    pairs = backend_pairs(ok, keys)
    rep.add("## Back end (loop closures)")
    rep.add()
    rep.add("Runs with a back end (pose graph and loop closure) against the same front end alone. "
            "Closures accepted and rejected are those of `result/loops.csv`, as metrics.json "
            "`loop_closures` counts them; false ones are accepted closures whose relative pose the "
            "truth contradicts (by more than %g m or %g deg with evaluate's defaults). n/a: the "
            "run has no back end (or, for false, no truth for its closures). The frame time is "
            "the mean `time_ms` of the processed frames of `result/frames.csv`: a back-end run's "
            "includes the closures it tried at each keyframe, not its final optimisation and map "
            "rebuild." % (LOOP_FALSE_TRANSLATION_M, LOOP_FALSE_ROTATION_DEG))
    rep.add()
    backend_table(rep, rows)
    summary, per_pair = backend_sentences(pairs, keys)
    # the summary is the Findings' back-end line; here only when it adds to the pairs' sentences
    for sentence in per_pair + (summary if len(pairs) > 1 else []):
        rep.add("- " + sentence)
    rep.add()
    rep.add("Top view (world x-y, z up) of each input filter: the truth (black, start marked), the "
            "front-end-only run (blue, dashed) and the back-end run (red), each aligned to the "
            "truth by SE(3) as ATE does; the accepted closures are segments between the positions "
            "of their two keyframes on the back-end trajectory (green; magenta where the truth "
            "contradicts the closure by more than %g m or %g deg)." % (
                LOOP_FALSE_TRANSLATION_M, LOOP_FALSE_ROTATION_DEG))
    rep.add()
    loop_trajectory_plot(rep, pairs, keys)
    return summary
