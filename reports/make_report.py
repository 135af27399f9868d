#!/usr/bin/env python3
"""Report generator of rgbdlab: turns a sweep folder or a run folder into REPORT_DIR/report.md.

usage: make_report.py SWEEP_DIR|RUN -o REPORT_DIR

  SWEEP_DIR  a folder written by `rgbdlab sweep` (results.sqlite, runs/<id>/...)
  RUN        a folder written by `rgbdlab run` (result/metrics.json, dataset/...), or a result
             folder holding metrics.json

report.md holds: what was run and what failed, findings computed from the numbers, a metrics table
(means and standard deviations over seeds when there are several), one PNG of metric-versus-parameter
plots for each swept numeric key, the per-frame registration time of each run (result/frames.csv)
and top-view trajectories (dataset/groundtruth.txt, result/trajectory.txt aligned to it as ATE does,
dataset/odometry.txt), and top-view pictures of a few runs' maps coloured by the distance of each
point to the true surface (result/map_error.ply). Where runs have a back end (loop closure), a
section puts their loop closures (metrics.json loop_closures, result/loops.csv) beside the same
front end alone: a table, sentences, and top views of both trajectories with the accepted closures.
Needs Python 3, numpy and matplotlib (Agg backend); nothing else.
"""

import argparse
import os
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_claims  # noqa: E402  (the papers' claims with verdicts)
import paper_tables  # noqa: E402  (the papers' numbers, beside which the paper studies are shown)
from map_pictures import perspective_picture  # noqa: E402
from run_plots import (  # noqa: E402
    frame_time_plot,
    legend_below,
    run_labels,
    runs_key_table,
    trajectory_plots,
)
import reproducibility  # noqa: E402  (version, study hash, noise, reproduce.json)
from report_io import (  # noqa: E402
    load_sweep,
    load_run,
    run_file,
    read_tum,
    read_vertex_ply,
    number,
    fmt,
    spearman,
    Report,
    short,
    group_label,
    groups_over_seeds,
    mean_std,
    varies,
    numeric_keys,
    categorical_keys,
    MAX_TABLE_ROWS,
)
from backend_report import (  # noqa: E402
    has_backend,
    backend_section,
)

# headline metrics: column, label, whether lower is better
METRICS = [
    ("ate_rmse_m", "ATE RMSE [m]", True),
    ("rpe_trans_rmse_m", "RPE translation RMSE [m]", True),
    ("rpe_rot_rmse_deg", "RPE rotation RMSE [deg]", True),
    ("map_accuracy_mean_m", "map accuracy, mean [m]", True),
    ("map_precision", "map precision", False),
    ("map_recall", "map recall", False),
    ("map_fscore", "map F-score", False),
    ("integrity", "integrity", False),
    ("overlap_mean", "overlap, mean", False),
    ("decisions_accepted_pct", "accepted [%]", False),
    ("decisions_rejected_pct", "rejected [%]", True),
    ("decisions_forced_pct", "forced [%]", True),
    ("decisions_dropped_pct", "dropped [%]", True),
    ("timing_frame_ms_mean", "frame time, mean [ms]", True),
    ("timing_frame_ms_p95", "frame time, p95 [ms]", True),
    ("timing_realtime_factor", "real-time factor", False),
]
LABELS = {c: label for c, label, _ in METRICS}
LOWER_IS_BETTER = {c: lower for c, _, lower in METRICS}
# the metrics the findings and plots talk about first
PLOTTED = ["ate_rmse_m", "rpe_trans_rmse_m", "map_fscore", "integrity", "decisions_accepted_pct",
           "decisions_dropped_pct", "timing_frame_ms_mean", "timing_realtime_factor"]
# map error pictures: at most this many runs, colours clipped at this distance
MAX_MAP_ERROR_RUNS = 6
MAP_ERROR_CLIP_CM = 10.0


def present_metrics(rows):
    return [c for c, _, _ in METRICS if any(number(r.get(c)) is not None for r in rows)]


def findings(rows, ok, keys, num_keys, metrics):
    out = []
    statuses = {}
    for r in rows:
        statuses[r.get("status")] = statuses.get(r.get("status"), 0) + 1
    parts = ["%d %s" % (n, s) for s, n in sorted(statuses.items(), key=lambda x: -x[1])]
    out.append("%d run%s: %s." % (len(rows), "" if len(rows) == 1 else "s", ", ".join(parts)))
    bad = [r for r in rows if r.get("status") != "ok"]
    if bad:
        out.append("Not ok: " + "; ".join("%s (%s: %s)" % (r["run_id"], r.get("status"),
                                                           (r.get("message") or "")[:120])
                                          for r in bad[:3]) + ("; ..." if len(bad) > 3 else "") + ".")
    if not ok:
        out.append("No run finished, so there are no numbers to compare.")
        return out

    # best and worst of the headline metrics
    for c in [m for m in PLOTTED if m in metrics][:4]:
        vals = [(number(r.get(c)), r["run_id"]) for r in ok if number(r.get(c)) is not None]
        if len(vals) < 2:
            if vals:
                out.append("%s is %s (%s)." % (LABELS[c], fmt(vals[0][0]), vals[0][1]))
            continue
        vals.sort()
        if vals[0][0] == vals[-1][0]:
            out.append("%s is %s in every finished run." % (LABELS[c], fmt(vals[0][0])))
            continue
        best, worst = (vals[0], vals[-1]) if LOWER_IS_BETTER[c] else (vals[-1], vals[0])
        out.append("%s ranges from %s (best, %s) to %s (worst, %s)." % (
            LABELS[c], fmt(best[0]), best[1], fmt(worst[0]), worst[1]))

    # trends with each swept numeric key, within each line of the plots (the other keys, the
    # scenario and the pipeline held fixed; seeds pooled)
    for k in num_keys:
        lines = {}
        for r in ok:
            lines.setdefault(group_label(r, [o for o in keys if o != k]), []).append(r)
        for c in [m for m in PLOTTED if m in metrics and varies(ok, m)][:5]:
            rhos = {}
            for label, members in lines.items():
                pts = [(number(r.get(k)), number(r.get(c))) for r in members]
                pts = [(x, y) for x, y in pts if x is not None and y is not None]
                rho = spearman([p[0] for p in pts], [p[1] for p in pts])
                if rho is not None:
                    rhos[label] = (rho, pts)
            if not rhos:
                continue
            ends = []
            for label, (rho, pts) in sorted(rhos.items()):
                xs = sorted(set(p[0] for p in pts))
                lo = np.mean([y for x, y in pts if x == xs[0]])
                hi = np.mean([y for x, y in pts if x == xs[-1]])
                means = [np.mean([y for x, y in pts if x == v]) for v in xs]
                best = xs[int(np.argmin(means) if LOWER_IS_BETTER[c] else np.argmax(means))]
                ends.append("%s%s at %s to %s at %s (rho %.2f, best mean at %s)" % (
                    "" if len(rhos) == 1 else label + ": ", fmt(lo), fmt(xs[0]), fmt(hi),
                    fmt(xs[-1]), rho, fmt(best)))
            signs = set(np.sign(rho) if abs(rho) >= 0.5 else 0 for rho, _ in rhos.values())
            if signs == {1}:
                verdict = "rises with %s" % k
            elif signs == {-1}:
                verdict = "falls with %s" % k
            elif signs == {0}:
                verdict = "shows no monotonic trend with %s" % k
            else:
                verdict = "moves differently with %s in different lines" % k
            if len(rhos) > 1 and len(signs) == 1 and 0 not in signs:
                verdict += " in every line"
            out.append("%s %s (Spearman rank correlation over runs): %s." % (
                LABELS[c], verdict, "; ".join(ends)))

    # each categorical key: mean per value, other keys and seeds pooled
    for k in categorical_keys(ok, keys, num_keys):
        values = sorted(set(str(r.get(k)) for r in ok))
        for c in [m for m in PLOTTED if m in metrics and varies(ok, m)][:4]:
            means = []
            for v in values:
                m, _ = mean_std([number(r.get(c)) for r in ok if str(r.get(k)) == v])
                if m is not None:
                    means.append((m, v))
            if len(means) < 2:
                continue
            best = (min if LOWER_IS_BETTER[c] else max)(means)
            out.append("Mean %s by %s: %s; best with %s = %s." % (
                LABELS[c], k, ", ".join("%s %s" % (v, fmt(m)) for m, v in means), k, best[1]))

    # pipelines side by side
    pipelines = sorted(set(r.get("pipeline") for r in ok if r.get("pipeline")))
    if len(pipelines) > 1:
        for c in [m for m in ("ate_rmse_m", "map_fscore", "timing_frame_ms_mean") if m in metrics]:
            means = []
            for p in pipelines:
                m, sd = mean_std([number(r.get(c)) for r in ok if r.get("pipeline") == p])
                if m is not None:
                    means.append((m, short(p), sd))
            if len(means) < 2:
                continue
            means.sort(key=lambda x: x[0], reverse=not LOWER_IS_BETTER[c])
            sentence = "By pipeline, mean %s: %s; %s is best" % (
                LABELS[c], ", ".join("%s %s" % (n, fmt(m)) for m, n, _ in means), means[0][1])
            # an ordering inside the seed-to-seed spread is not a result
            (m0, n0, s0), (m1, n1, s1) = means[0], means[1]
            spread = max(x for x in (s0, s1, 0.0) if x is not None)
            if spread > 0 and abs(m0 - m1) < spread:
                sentence += (", but its lead over %s (%s) is smaller than the spread of their runs "
                             "(std up to %s), so the ordering is not established" % (
                                 n1, fmt(abs(m0 - m1)), fmt(spread)))
            out.append(sentence + ".")

    # seeds: how much of the spread is chance
    groups = groups_over_seeds(ok, keys)
    if any(len(g) > 1 for g in groups.values()) and "ate_rmse_m" in metrics:
        rel = []
        for g in groups.values():
            m, s = mean_std([number(r.get("ate_rmse_m")) for r in g])
            if m and s is not None:
                rel.append(s / m)
        if rel:
            out.append("Across seeds, the standard deviation of the ATE RMSE is a median %.0f %% of "
                       "its mean: differences smaller than that are within seed-to-seed noise." % (
                           100 * float(np.median(rel))))

    # real time
    rtf = [(number(r.get("timing_realtime_factor")), r["run_id"]) for r in ok]
    rtf = [x for x in rtf if x[0] is not None]
    slow = [x for x in rtf if x[0] < 1.0]
    if rtf:
        if slow:
            out.append("%d of %d runs process frames slower than the sensor delivers them "
                       "(real-time factor < 1, lowest %s in %s)." % (
                           len(slow), len(rtf), fmt(min(slow)[0]), min(slow)[1]))
        else:
            out.append("Every run keeps up with the sensor (real-time factor >= 1, lowest %s)." %
                       fmt(min(rtf)[0]))
    dropped = [number(r.get("decisions_dropped_pct")) for r in ok]
    dropped = [d for d in dropped if d]
    if dropped:
        out.append("%d runs drop frames in real-time mode, up to %s %% of them." % (
            len(dropped), fmt(max(dropped))))
    return out


def metrics_tables(rep, rows, keys, metrics):
    groups = groups_over_seeds(rows, keys)
    several_seeds = any(len(g) > 1 for g in groups.values())
    if several_seeds:
        rep.add("### Means over seeds (mean ± std, n = ok runs)")
        rep.add()
        header = ["scenario", "pipeline"] + keys + ["n"] + [LABELS[c] for c in metrics]
        body = []
        for g, members in groups.items():
            ok = [r for r in members if r.get("status") == "ok"]
            cells = [short(g[0]), short(g[1])] + list(g[2:]) + ["%d/%d" % (len(ok), len(members))]
            for c in metrics:
                m, s = mean_std([number(r.get(c)) for r in ok])
                cells.append("null" if m is None else fmt(m) + ("" if s is None else " ± " + fmt(s, 2)))
            body.append(cells)
        rep.table(header, body)
    rep.add("### Every run")
    rep.add()
    header = ["run", "status"] + keys + (["seed"] if any(r.get("seed") is not None for r in rows)
                                         else []) + [LABELS[c] for c in metrics]
    body = []
    for r in rows[:MAX_TABLE_ROWS]:
        cells = [r["run_id"], r.get("status")] + [fmt(r.get(k)) for k in keys]
        if "seed" in header:
            cells.append(fmt(r.get("seed")))
        cells += [fmt(number(r.get(c))) for c in metrics]
        body.append(cells)
    rep.table(header, body)
    if len(rows) > MAX_TABLE_ROWS:
        rep.add("(%d more runs in results.csv)" % (len(rows) - MAX_TABLE_ROWS))
        rep.add()


def parameter_plots(rep, ok, keys, num_keys, metrics):
    shown = [m for m in PLOTTED if m in metrics and varies(ok, m)]
    if not shown:
        rep.add("Every headline metric has the same value in every run: nothing to plot.")
        rep.add()
        return
    cols = min(len(shown), 4)
    nrows = (len(shown) + cols - 1) // cols
    for k in num_keys:
        others = [o for o in keys if o != k]
        fig, axes = plt.subplots(nrows, cols, figsize=(3.8 * cols, 3.2 * nrows), squeeze=False)
        for ax in axes.flat[len(shown):]:
            ax.axis("off")
        lines = {}
        for r in ok:
            label = group_label(r, others)
            lines.setdefault(label, []).append(r)
        for ax, c in zip(axes.flat, shown):
            for label, members in sorted(lines.items()):
                xs = sorted(set(number(r.get(k)) for r in members))
                means, stds = [], []
                for x in xs:
                    m, s = mean_std([number(r.get(c)) for r in members if number(r.get(k)) == x])
                    means.append(np.nan if m is None else m)
                    stds.append(0.0 if s is None else s)
                ax.errorbar(xs, means, yerr=stds, marker="o", capsize=3, label=label)
            ax.set_xlabel(k)
            ax.set_title(LABELS[c], fontsize=9)
            ax.grid(alpha=0.3)
        if len(lines) > 1:
            legend_below(fig, axes[0][0])
        name = "param_" + "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in k) + ".png"
        rep.figure(fig, name, "metrics versus " + k)


def category_plots(rep, ok, keys, cat_keys, metrics):
    shown = [m for m in PLOTTED if m in metrics and varies(ok, m)]
    if not shown:
        return
    cols = min(len(shown), 4)
    nrows = (len(shown) + cols - 1) // cols
    for k in cat_keys:
        values = sorted(set(str(r.get(k)) for r in ok))
        lines = {}
        for r in ok:
            lines.setdefault(group_label(r, [o for o in keys if o != k]), []).append(r)
        width = 0.8 / max(len(lines), 1)
        fig, axes = plt.subplots(nrows, cols, figsize=(3.8 * cols, 3.2 * nrows), squeeze=False)
        for ax in axes.flat[len(shown):]:
            ax.axis("off")
        for ax, c in zip(axes.flat, shown):
            for n, (label, members) in enumerate(sorted(lines.items())):
                means, stds = [], []
                for v in values:
                    m, sd = mean_std([number(r.get(c)) for r in members if str(r.get(k)) == v])
                    means.append(np.nan if m is None else m)
                    stds.append(0.0 if sd is None else sd)
                ax.bar(np.arange(len(values)) + n * width, means, width, yerr=stds, capsize=3,
                       label=label)
            ax.set_xticks(np.arange(len(values)) + width * (len(lines) - 1) / 2)
            ax.set_xticklabels(values)
            ax.set_xlabel(k)
            ax.set_title(LABELS[c], fontsize=9)
            ax.grid(alpha=0.3, axis="y")
        if len(lines) > 1:
            legend_below(fig, axes[0][0])
        name = "param_" + "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in k) + ".png"
        rep.figure(fig, name, "metrics by " + k)


def map_error_runs(ok):
    """A handful of runs for the map error pictures: per scenario and pipeline, the run at the
    first and at the middle matrix point (run order), among runs with result/map_error.ply."""
    groups = {}
    for r in ok:
        if run_file(r, "result/map_error.ply", "map_error.ply"):
            groups.setdefault((r.get("scenario"), r.get("pipeline")), []).append(r)
    chosen = []
    for members in groups.values():
        for r in (members[0], members[len(members) // 2]):
            if not any(r is c for c in chosen):
                chosen.append(r)
    # first runs of every group before middle runs, when there are too many
    firsts = [m[0] for m in groups.values()]
    order = sorted(range(len(chosen)), key=lambda i: (not any(chosen[i] is f for f in firsts), i))
    return [chosen[i] for i in order][:MAX_MAP_ERROR_RUNS], len(chosen)


def map_error_plots(rep, ok, labels, rgbdlab=None):
    runs, available = map_error_runs(ok)
    if not runs:
        rep.add("No result/map_error.ply in the runs: no map error pictures (runs made before "
                "`rgbdlab evaluate` wrote it, or maps that were not scored).")
        rep.add()
        return
    rep.add("Map points seen from above (world x-y, z up), coloured by their distance to the true "
            "surface (`result/map_error.ply`, after the map alignment the map score uses), clipped "
            "at %g cm; the worst points are drawn last, on top. The black line is the true camera "
            "path. Beside each, the same map in perspective next to the true scene "
            "(`dataset/scene.ply`), ceiling cut away (`rgbdlab render`). One run per scenario and "
            "pipeline at the first and the middle matrix point." % MAP_ERROR_CLIP_CM)
    rep.add()
    body = []
    for r in runs:
        path = run_file(r, "result/map_error.ply", "map_error.ply")
        cloud = read_vertex_ply(path)
        if cloud is None or not {"x", "y", "distance"} <= set(cloud.dtype.names or ()):
            body.append([r["run_id"], "unreadable", "", "", ""])
            continue
        d_cm = 100.0 * np.asarray(cloud["distance"], float)
        finite = np.isfinite(d_cm)
        x, y, d_cm = np.asarray(cloud["x"])[finite], np.asarray(cloud["y"])[finite], d_cm[finite]
        order = np.argsort(d_cm, kind="stable")
        fig, ax = plt.subplots(figsize=(7.0, 5.2))
        # small markers, smaller the more points there are
        size = float(np.clip(60000.0 / max(len(d_cm), 1), 0.4, 4.0))
        sc = ax.scatter(x[order], y[order], c=np.clip(d_cm[order], 0, MAP_ERROR_CLIP_CM), s=size,
                        marker="o", linewidths=0, cmap="viridis", vmin=0, vmax=MAP_ERROR_CLIP_CM,
                        rasterized=True)
        gt = run_file(r, "dataset/groundtruth.txt")
        if gt:
            _, p_gt, _ = read_tum(gt)
            if len(p_gt):
                ax.plot(p_gt[:, 0], p_gt[:, 1], "k-", lw=0.8)
        bar = fig.colorbar(sc, ax=ax)
        bar.set_label("distance to the true surface [cm] (clipped at %g)" % MAP_ERROR_CLIP_CM)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_title(labels[r["run_id"]], fontsize=9)
        ax.grid(alpha=0.3)
        name = "map_error_" + "".join(ch if ch.isalnum() or ch in "._-" else "_"
                                      for ch in r["run_id"]) + ".png"
        rep.figure(fig, name, "map error, top view: " + r["run_id"])
        perspective_picture(rep, r, path, rgbdlab, MAP_ERROR_CLIP_CM, run_file)
        tau_cm = 100.0 * (number(r.get("map_tau_m")) or 0.05)
        body.append([labels[r["run_id"]], len(d_cm), fmt(float(np.median(d_cm)) if len(d_cm) else None),
                     fmt(float(np.percentile(d_cm, 95)) if len(d_cm) else None),
                     fmt(100.0 * float(np.mean(d_cm <= tau_cm)) if len(d_cm) else None)])
    rep.table(["run", "points drawn", "median [cm]", "p95 [cm]", "within tau [%]"], body)
    if available > len(runs):
        rep.add("(%d more runs not drawn)" % (available - len(runs)))
        rep.add()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", help="sweep folder (results.sqlite) or run folder")
    parser.add_argument("-o", "--output", required=True, help="report folder to write")
    parser.add_argument("--final-output", help="where the report folder moves once written "
                        "(rgbdlab report writes a staging folder), for the messages")
    parser.add_argument("--rgbdlab", help="the rgbdlab binary, for the perspective map pictures "
                        "(`rgbdlab render`); without it there are none")
    args = parser.parse_args()

    # a corrupt input is one line naming the file, not a traceback
    if os.path.isfile(os.path.join(args.input, "results.sqlite")):
        source = os.path.join(args.input, "results.sqlite")
        try:
            name, keys, rows, meta = load_sweep(args.input)
        except (sqlite3.Error, ValueError, KeyError, OSError) as e:
            sys.exit("make_report.py: %s: cannot read the sweep's results: %s" % (source, e))
        kind = "sweep"
    else:
        try:
            name, keys, rows, meta = load_run(args.input)
        except (ValueError, KeyError, OSError) as e:
            sys.exit("make_report.py: %s" % e)
        kind = "run"
    os.makedirs(args.output, exist_ok=True)
    ok = [r for r in rows if r.get("status") == "ok"]
    metrics = present_metrics(ok)
    num_keys = numeric_keys(ok, keys)

    rep = Report(args.output)
    rep.add("# %s" % name)
    rep.add()
    rep.add("Generated by `reports/make_report.py` from the %s folder `%s`." % (
        kind, os.path.normpath(args.input)))
    if meta.get("source"):
        rep.add("Sweep file: `%s`; %s points." % (meta["source"], meta.get("points", "?")))
    if keys:
        rep.add("Swept keys: " + ", ".join("`%s`" % k for k in keys) + ".")
    scen = sorted(set(short(r.get("scenario")) for r in rows if r.get("scenario")))
    pipes = sorted(set(short(r.get("pipeline")) for r in rows if r.get("pipeline")))
    if scen:
        rep.add("Scenarios: " + ", ".join(scen) + ". Pipelines: " + ", ".join(pipes) + ".")
    rep.add()
    rep.add("## Findings")
    rep.add()
    backend_runs = any(has_backend(r) for r in ok)
    for sentence in findings(rows, ok, keys, num_keys, metrics):
        rep.add("- " + sentence)
    if backend_runs:
        # the back end's summary, written from its section's numbers (filled in below)
        summary_at = len(rep.lines)
    rep.add()
    rep.add("## Metrics")
    rep.add()
    if metrics:
        metrics_tables(rep, rows, keys, metrics)
    else:
        rep.add("No metrics: no run finished.")
        rep.add()
    for line in paper_tables.sections(name, ok) + paper_claims.section(name, ok):
        rep.add(line)
    if kind == "sweep" and metrics:
        reproducibility.section(rep, meta, ok, metrics)
    bad = [r for r in rows if r.get("status") != "ok"]
    if bad:
        rep.add("### Failed runs")
        rep.add()
        rep.table(["run", "status", "message"], [[r["run_id"], r.get("status"), r.get("message") or ""]
                                                 for r in bad])
    if backend_runs:
        summary = backend_section(rep, rows, ok, keys)
        rep.lines[summary_at:summary_at] = ["- Back end: " + " ".join(summary) +
                                            " (see Back end (loop closures) below)"]
    cat_keys = categorical_keys(ok, keys, num_keys)
    if (num_keys or cat_keys) and metrics:
        rep.add("## Metrics versus parameters")
        rep.add()
        rep.add("Mean over seeds with the standard deviation as error bars; one line (or bar) per "
                "combination of the other keys, scenario and pipeline.")
        rep.add()
        parameter_plots(rep, ok, keys, num_keys, metrics)
        category_plots(rep, ok, keys, cat_keys, metrics)
    def test_of(r):
        return paper_tables.test_name(name, r)

    labels = run_labels(ok, lambda r: "%s %s" % (test_of(r), short(r.get("pipeline")))
                        if test_of(r) else None)
    runs_key_table(rep, ok, keys, labels)
    rep.add("## Per-frame time")
    rep.add()
    frame_time_plot(rep, ok, labels)
    rep.add("## Trajectories")
    rep.add()
    trajectory_plots(rep, ok, labels, test_of if any(test_of(r) for r in ok) else None)
    rep.add("## Map error")
    rep.add()
    map_error_plots(rep, ok, labels, args.rgbdlab)
    rep.write()
    print("report: wrote %s" % os.path.join(args.final_output or args.output, "report.md"))


if __name__ == "__main__":
    try:
        main()
    except Exception as e:  # noqa: BLE001  one line, not a traceback: what failed
        sys.exit("make_report.py: error: %s: %s" % (type(e).__name__, e))
