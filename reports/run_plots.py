"""The report's per-run plots: short run labels with their key table, per-frame times against
time, and trajectories (top views, or heading against time where the camera turns in place),
one panel per run or, where the study names its tests (paper 001's T1..T8), per test."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from report_io import (  # noqa: E402
    associate,
    fmt,
    number,
    quat_to_matrix,
    read_frames,
    read_tum,
    run_file,
    short,
    umeyama_se3,
)

MAX_RUN_PLOTS = 8
# a run whose true camera stays within this of one place is drawn as heading against time
IN_PLACE_EXTENT_M = 0.1


def run_labels(ok, test_label=None):
    """run_id -> the short label plots use: the study's test name where it has one (`test_label`,
    e.g. "T5 3dlm_icp"), else R1, R2, ... in run order; `runs_key_table` says what each is."""
    labels, used = {}, set()
    for n, r in enumerate(sorted(ok, key=lambda r: r["run_id"])):
        label = (test_label(r) if test_label else None) or "R%d" % (n + 1)
        if label in used:
            label += " (%s)" % r["run_id"].split("_")[0]
        used.add(label)
        labels[r["run_id"]] = label
    return labels


def runs_key_table(rep, ok, keys, labels):
    """The table of what each short label is: its whole run id, scenario, pipeline, swept values
    and seed."""
    rep.add("## Runs in the plots")
    rep.add()
    rep.add("Plots name runs by these short labels.")
    rep.add()
    rows = []
    for r in sorted(ok, key=lambda r: r["run_id"]):
        rows.append([labels[r["run_id"]], r["run_id"], short(r.get("scenario")),
                     short(r.get("pipeline"))] + [fmt(r.get(k)) for k in keys] +
                    [r.get("seed", "")])
    rep.table(["label", "run", "scenario", "pipeline"] + keys + ["seed"], rows)


def legend_below(fig, ax, columns=3):
    """The legend of `ax` under the figure, where it covers no data."""
    handles, names = ax.get_legend_handles_labels()
    if handles:
        fig.legend(handles, names, loc="upper center", bbox_to_anchor=(0.5, 0.0), fontsize=7,
                   ncol=min(columns, len(handles)), frameon=False)


def frame_time_plot(rep, ok, labels):
    runs = []
    for r in sorted(ok, key=lambda r: r["run_id"]):
        path = run_file(r, "result/frames.csv", "frames.csv")
        if path:
            runs.append((r, read_frames(path)))
    if not runs:
        rep.add("No result/frames.csv in the runs: no per-frame times.")
        rep.add()
        return
    fig, ax = plt.subplots(figsize=(8, 3.6))
    body = []
    for r, frames in runs[:MAX_RUN_PLOTS]:
        stamps = [number(f.get("timestamp")) for f in frames]
        t0 = next((s for s in stamps if s is not None), 0.0)
        done = [i for i, f in enumerate(frames) if number(f.get("time_ms")) is not None and
                stamps[i] is not None and f.get("decision") not in ("dropped", "skipped")]
        t = np.array([number(frames[i]["time_ms"]) for i in done])
        ax.plot([stamps[i] - t0 for i in done], t, ".-", ms=3, lw=0.8, label=labels[r["run_id"]])
        decisions = {}
        for f in frames:
            decisions[f.get("decision")] = decisions.get(f.get("decision"), 0) + 1
        body.append([labels[r["run_id"]], len(frames), fmt(t.mean() if len(t) else None),
                     fmt(np.percentile(t, 95) if len(t) else None), fmt(t.max() if len(t) else None),
                     ", ".join("%s %d" % kv for kv in sorted(decisions.items()))])
    ax.set_xlabel("time since the first frame [s]")
    ax.set_ylabel("time [ms]")
    ax.set_title("per-frame processing time (processed frames)")
    ax.grid(alpha=0.3)
    legend_below(fig, ax, columns=4)
    rep.figure(fig, "frame_times.png", "per-frame time")
    rep.table(["run", "frames", "mean [ms]", "p95 [ms]", "max [ms]", "decisions"], body)
    if len(runs) > MAX_RUN_PLOTS:
        rep.add("(%d more runs not plotted)" % (len(runs) - MAX_RUN_PLOTS))
        rep.add()


def aligned_estimate(row, t_gt, p_gt, q_gt):
    """The estimate's (stamps, positions, rotation matrices) in the truth's frame: SE(3)-aligned
    as ATE does, or with its first pose put on the truth where there are too few poses; None
    without an estimate."""
    est_path = run_file(row, "result/trajectory.txt", "trajectory.txt")
    if not est_path:
        return None
    t_est, p_est, q_est = read_tum(est_path)
    pairs = associate(t_est, t_gt)
    if not pairs:
        return None
    if len(pairs) >= 3:
        i, j = np.array(pairs).T
        rot, trans = umeyama_se3(p_est[i], p_gt[j])
        p_al = p_est @ rot.T + trans
    else:
        i, j = pairs[0]
        rot = quat_to_matrix(q_gt[j]) @ quat_to_matrix(q_est[i]).T
        p_al = (p_est - p_est[i]) @ rot.T + p_gt[j]
    return t_est, p_al, [rot @ quat_to_matrix(q) for q in q_est]


def heading_deg(rotations):
    """The optical axis's heading in the world's x-y plane, unwrapped [deg]."""
    h = [math.atan2(r[1, 2], r[0, 2]) for r in rotations]
    return np.degrees(np.unwrap(h)) if h else np.array([])


def turns_in_place(p_gt):
    return len(p_gt) > 1 and float(np.max(np.ptp(p_gt[:, :2], axis=0))) < IN_PLACE_EXTENT_M


def draw_run(ax, row, label, colour, in_place, with_truth):
    t_gt, p_gt, q_gt = read_tum(run_file(row, "dataset/groundtruth.txt"))
    est = aligned_estimate(row, t_gt, p_gt, q_gt)
    t0 = t_gt[0] if len(t_gt) else 0.0
    mark = "o" if len(t_gt) < 30 else None  # a few poses: show where they are
    if in_place:
        if with_truth:
            ax.plot(t_gt - t0, heading_deg([quat_to_matrix(q) for q in q_gt]), "k-", lw=1.2,
                    marker=mark, label="truth")
        if est:
            ax.plot(est[0] - t0, heading_deg(est[2]), "--", color=colour, lw=1.0, marker=mark,
                    label="estimate " + label)
        return
    if with_truth:
        ax.plot(p_gt[:, 0], p_gt[:, 1], "k-", lw=1.2, label="truth (camera)")
        odo_path = run_file(row, "dataset/odometry.txt")
        if odo_path:
            _, p_odo, _ = read_tum(odo_path)
            if len(p_odo):
                ax.plot(p_odo[:, 0], p_odo[:, 1], ":", color="tab:blue", lw=1.0,
                        label="odometry (base)")
    if est:
        ax.plot(est[1][:, 0], est[1][:, 1], "--", color=colour, lw=1.0,
                label="estimate " + label + " (SE3-aligned)")


def trajectory_plots(rep, ok, labels, test_of=None):
    """One panel per run, or per test where `test_of(row)` names the study's tests; each draws
    the true camera and the aligned estimates from above, or their heading against time where
    the camera turns in place (a turntable)."""
    runs = [r for r in sorted(ok, key=lambda r: r["run_id"])
            if run_file(r, "dataset/groundtruth.txt")]
    if not runs:
        rep.add("No dataset/groundtruth.txt in the runs: no trajectories.")
        rep.add()
        return
    panels = {}
    for r in runs:
        key = (test_of(r) if test_of else None) or r["run_id"]
        panels.setdefault(key, []).append(r)
    keys = list(panels)[:MAX_RUN_PLOTS]
    cols = min(len(keys), 4 if test_of else 3)
    nrows = (len(keys) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.9 * nrows), squeeze=False)
    for ax in axes.flat[len(keys):]:
        ax.axis("off")
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    any_in_place = False
    for ax, key in zip(axes.flat, keys):
        members = panels[key]
        _, p_gt, _ = read_tum(run_file(members[0], "dataset/groundtruth.txt"))
        in_place = turns_in_place(p_gt)
        any_in_place = any_in_place or in_place
        for n, r in enumerate(members):
            draw_run(ax, r, labels[r["run_id"]] if len(members) == 1 or not test_of else
                     short(r.get("pipeline")), colours[(n + 1) % len(colours)], in_place, n == 0)
        if in_place:
            ax.set_xlabel("time [s]")
            ax.set_ylabel("camera heading [deg]")
        else:
            ax.set_aspect("equal", adjustable="datalim")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
        ax.set_title(key if test_of else labels[key], fontsize=9)
        ax.grid(alpha=0.3)
        handles, names = ax.get_legend_handles_labels()
        ax.legend(handles, names, fontsize=6, loc="upper center", bbox_to_anchor=(0.5, -0.18),
                  frameon=False, ncol=2)
    caption = ("trajectories: heading against time (camera turning in place)" if any_in_place
               else "top-view trajectories")
    rep.figure(fig, "trajectories.png", caption)
    if len(panels) > MAX_RUN_PLOTS:
        rep.add("(%d more panels not drawn)" % (len(panels) - MAX_RUN_PLOTS))
        rep.add()
