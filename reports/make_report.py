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
import csv
import json
import math
import os
import re
import sqlite3
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import paper_tables  # noqa: E402  (the papers' numbers, beside which the paper studies are shown)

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
MAX_RUN_PLOTS = 8
MAX_TABLE_ROWS = 200
# map error pictures: at most this many runs, colours clipped at this distance
MAX_MAP_ERROR_RUNS = 6
MAP_ERROR_CLIP_CM = 10.0


# ---------------------------------------------------------------------------------------------
# input


def flatten(obj, prefix=""):
    """metrics.json flattened as results.sqlite stores it: nested keys joined with '_'."""
    out = {}
    for key, value in obj.items():
        name = key if not prefix else prefix + "_" + key
        if isinstance(value, dict):
            out.update(flatten(value, name))
        elif isinstance(value, bool):
            out[name] = int(value)
        elif isinstance(value, list):
            out[name] = json.dumps(value)
        else:
            out[name] = value
    return out


def find_metrics(run_dir):
    for rel in ("result/metrics.json", "metrics.json"):
        path = os.path.join(run_dir, rel)
        if os.path.isfile(path):
            return path
    return None


def load_sweep(sweep_dir):
    db = sqlite3.connect("file:" + os.path.join(sweep_dir, "results.sqlite") + "?mode=ro", uri=True)
    db.row_factory = sqlite3.Row
    meta = {r["key"]: r["value"] for r in db.execute("SELECT key, value FROM sweep")}
    rows = [dict(r) for r in db.execute("SELECT * FROM runs ORDER BY run_index, run_id")]
    db.close()
    keys = json.loads(meta.get("matrix_keys", "[]"))
    for row in rows:
        row["_dir"] = os.path.join(sweep_dir, "runs", row["run_id"])
    name = meta.get("name") or os.path.basename(os.path.normpath(sweep_dir))
    return name, keys, rows, meta


def load_run(run_dir):
    path = find_metrics(run_dir)
    if path is None:
        sys.exit("make_report.py: %s: no result/metrics.json or metrics.json" % run_dir)
    with open(path) as f:
        row = flatten(json.load(f))
    row.update({"run_id": os.path.basename(os.path.normpath(run_dir)), "status": "ok",
                "message": "", "_dir": run_dir, "seed": None})
    info_path = os.path.join(run_dir, "run.json")
    if os.path.isfile(info_path):
        with open(info_path) as f:
            info = json.load(f)
        row["scenario"] = info.get("scenario")
        row["pipeline"] = info.get("pipeline")
    return row["run_id"], [], [row], {}


def run_file(row, *candidates):
    for rel in candidates:
        path = os.path.join(row["_dir"], rel)
        if os.path.isfile(path):
            return path
    return None


def read_tum(path):
    """TUM trajectory: (stamps [s], positions (n x 3), quaternions (n x 4))."""
    stamps, pos, quat = [], [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if not parts or parts[0].startswith("#") or len(parts) < 8:
                continue
            values = [float(v) for v in parts[:8]]
            stamps.append(values[0])
            pos.append(values[1:4])
            quat.append(values[4:8])
    return np.array(stamps), np.array(pos).reshape(-1, 3), np.array(quat).reshape(-1, 4)


def read_frames(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "<i2",
             "int16": "<i2", "ushort": "<u2", "uint16": "<u2", "int": "<i4", "int32": "<i4",
             "uint": "<u4", "uint32": "<u4", "float": "<f4", "float32": "<f4", "double": "<f8",
             "float64": "<f8"}


def read_vertex_ply(path):
    """The vertex element of a binary little-endian PLY without list properties (as
    result/map_error.ply), as a numpy structured array; None when the file is not of that form."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply\n") or end < 0:
        return None
    header = data[:end].decode("ascii", "replace").splitlines()
    if "format binary_little_endian 1.0" not in header:
        return None
    count, fields, element = None, [], None
    for line in header:
        parts = line.split()
        if parts[:1] == ["element"] and len(parts) == 3:
            if element == "vertex":
                break  # the vertex element must come first; later elements are ignored
            element = parts[1]
            if element != "vertex":
                return None
            count = int(parts[2])
        elif parts[:1] == ["property"] and element == "vertex":
            if len(parts) != 3 or parts[1] not in PLY_TYPES:
                return None
            fields.append((parts[2], PLY_TYPES[parts[1]]))
    if count is None or not fields:
        return None
    dtype = np.dtype(fields)
    body = end + len(b"end_header\n")
    if len(data) - body < count * dtype.itemsize:
        return None
    return np.frombuffer(data, dtype=dtype, count=count, offset=body)


# ---------------------------------------------------------------------------------------------
# numbers


def number(value):
    if value is None or isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value) if math.isfinite(value) else None
    try:
        v = float(value)
        return v if math.isfinite(v) else None
    except (TypeError, ValueError):
        return None


def fmt(value, digits=4):
    if value is None:
        return "null"
    if isinstance(value, str):
        return value
    v = float(value)
    if v == int(v) and abs(v) < 1e9:
        return str(int(v))
    return ("%." + str(digits) + "g") % v


def ranks(values):
    order = np.argsort(values, kind="mergesort")
    r = np.empty(len(values))
    r[order] = np.arange(len(values))
    # average ranks of ties
    for v in np.unique(values):
        idx = values == v
        r[idx] = r[idx].mean()
    return r


def spearman(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.all(x == x[0]) or np.all(y == y[0]):
        return None
    rx, ry = ranks(x), ranks(y)
    return float(np.corrcoef(rx, ry)[0, 1])


def umeyama_se3(src, dst):
    """R, t minimising |dst - (R src + t)| (Umeyama 1991 without scale), as the ATE alignment."""
    mu_s, mu_d = src.mean(axis=0), dst.mean(axis=0)
    cov = (dst - mu_d).T @ (src - mu_s) / len(src)
    u, _, vt = np.linalg.svd(cov)
    s = np.eye(3)
    if np.linalg.det(u) * np.linalg.det(vt) < 0:
        s[2, 2] = -1
    rot = u @ s @ vt
    return rot, mu_d - rot @ mu_s


def quat_to_matrix(q):
    """Rotation matrix of a TUM quaternion (qx, qy, qz, qw)."""
    x, y, z, w = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def associate(t_a, t_b, max_diff=0.02):
    """Index pairs (i, j) with |t_a[i] - t_b[j]| < max_diff, nearest first, one-to-one."""
    if len(t_a) == 0 or len(t_b) == 0:
        return []
    j = np.clip(np.searchsorted(t_b, t_a), 1, len(t_b) - 1) if len(t_b) > 1 else np.zeros(len(t_a), int)
    pairs, used = [], set()
    for i, jj in enumerate(j):
        cands = [c for c in (jj - 1, jj) if 0 <= c < len(t_b)]
        best = min(cands, key=lambda c: abs(t_b[c] - t_a[i]))
        if abs(t_b[best] - t_a[i]) < max_diff and best not in used:
            used.add(best)
            pairs.append((i, best))
    return pairs


# ---------------------------------------------------------------------------------------------
# the report


class Report:
    def __init__(self, out_dir):
        self.out_dir = out_dir
        self.lines = []

    def add(self, text=""):
        self.lines.append(text)

    def table(self, header, rows):
        self.add("| " + " | ".join(header) + " |")
        self.add("|" + "|".join("---" for _ in header) + "|")
        for r in rows:
            self.add("| " + " | ".join(str(c).replace("|", "/") for c in r) + " |")
        self.add()

    def figure(self, fig, name, caption):
        fig.tight_layout()
        fig.savefig(os.path.join(self.out_dir, name), dpi=110)
        plt.close(fig)
        self.add("![%s](%s)" % (caption, name))
        self.add()

    def write(self):
        with open(os.path.join(self.out_dir, "report.md"), "w") as f:
            f.write("\n".join(self.lines).rstrip() + "\n")


def run_title(row):
    """A run's id for a plot title, wrapped so that neighbouring panels' titles do not overlap."""
    # break after the underscores between keys, so that a value stays whole
    lines = textwrap.wrap(row["run_id"].replace("_", "_ "), 44)
    return "\n".join(line.replace(" ", "") for line in lines)


def short(path):
    return os.path.splitext(os.path.basename(path))[0] if path else "?"


def group_label(row, keys):
    parts = []
    if row.get("scenario"):
        parts.append(short(row["scenario"]))
    if row.get("pipeline"):
        parts.append(short(row["pipeline"]))
    parts += ["%s=%s" % (k.split(".")[-1], fmt(row.get(k))) for k in keys]
    return ", ".join(parts)


def groups_over_seeds(rows, keys):
    """(scenario, pipeline, params) -> rows; the seeds of one point are one group."""
    groups = {}
    for r in rows:
        g = (r.get("scenario"), r.get("pipeline")) + tuple(str(r.get(k)) for k in keys)
        groups.setdefault(g, []).append(r)
    return groups


def mean_std(values):
    v = [x for x in values if x is not None]
    if not v:
        return None, None
    return float(np.mean(v)), (float(np.std(v, ddof=1)) if len(v) > 1 else None)


def varies(rows, column):
    """Whether a metric takes more than one value over the rows."""
    return len(set(number(r.get(column)) for r in rows if number(r.get(column)) is not None)) > 1


def numeric_keys(rows, keys):
    out = []
    for k in keys:
        vals = [number(r.get(k)) for r in rows]
        if vals and all(v is not None for v in vals) and len(set(vals)) >= 2:
            out.append(k)
    return out


def categorical_keys(rows, keys, num_keys):
    """Swept keys that are not numeric but take several values among the rows."""
    return [k for k in keys if k not in num_keys and len(set(str(r.get(k)) for r in rows)) >= 2]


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
            axes[0][0].legend(fontsize=7)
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
            axes[0][0].legend(fontsize=7)
        name = "param_" + "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in k) + ".png"
        rep.figure(fig, name, "metrics by " + k)


def frame_time_plot(rep, ok):
    runs = []
    for r in ok:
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
        idx = [i for i, f in enumerate(frames) if number(f.get("time_ms")) is not None and
               f.get("decision") not in ("dropped", "skipped")]
        t = np.array([number(frames[i]["time_ms"]) for i in idx])
        ax.plot(idx, t, ".-", ms=3, lw=0.8, label=r["run_id"])
        decisions = {}
        for f in frames:
            decisions[f.get("decision")] = decisions.get(f.get("decision"), 0) + 1
        body.append([r["run_id"], len(frames), fmt(t.mean() if len(t) else None),
                     fmt(np.percentile(t, 95) if len(t) else None), fmt(t.max() if len(t) else None),
                     ", ".join("%s %d" % kv for kv in sorted(decisions.items()))])
    ax.set_xlabel("frame")
    ax.set_ylabel("time [ms]")
    ax.set_title("per-frame registration time (processed frames)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    rep.figure(fig, "frame_times.png", "per-frame time")
    rep.table(["run", "frames", "mean [ms]", "p95 [ms]", "max [ms]", "decisions"], body)
    if len(runs) > MAX_RUN_PLOTS:
        rep.add("(%d more runs not plotted)" % (len(runs) - MAX_RUN_PLOTS))
        rep.add()


def trajectory_plots(rep, ok):
    runs = [r for r in ok if run_file(r, "dataset/groundtruth.txt")]
    if not runs:
        rep.add("No dataset/groundtruth.txt in the runs: no trajectories.")
        rep.add()
        return
    runs = runs[:MAX_RUN_PLOTS]
    cols = min(len(runs), 3)
    nrows = (len(runs) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(4.4 * cols, 4.0 * nrows), squeeze=False)
    for ax in axes.flat[len(runs):]:
        ax.axis("off")
    for ax, r in zip(axes.flat, runs):
        t_gt, p_gt, _ = read_tum(run_file(r, "dataset/groundtruth.txt"))
        ax.plot(p_gt[:, 0], p_gt[:, 1], "k-", marker=".", lw=1.2, label="truth (camera)")
        est_path = run_file(r, "result/trajectory.txt", "trajectory.txt")
        if est_path:
            t_est, p_est, _ = read_tum(est_path)
            pairs = associate(t_est, t_gt)
            if len(pairs) >= 3:
                i, j = np.array(pairs).T
                rot, trans = umeyama_se3(p_est[i], p_gt[j])
                p_al = p_est @ rot.T + trans
                ax.plot(p_al[:, 0], p_al[:, 1], "r--", lw=1.0, label="estimate (SE3-aligned)")
            elif pairs:
                # too few poses for a fit: the first estimated pose put on its true pose
                i, j = pairs[0]
                _, _, q_gt = read_tum(run_file(r, "dataset/groundtruth.txt"))
                _, _, q_est = read_tum(est_path)
                rot = quat_to_matrix(q_gt[j]) @ quat_to_matrix(q_est[i]).T
                p_al = (p_est - p_est[i]) @ rot.T + p_gt[j]
                ax.plot(p_al[:, 0], p_al[:, 1], "r--", marker=".", lw=1.0,
                        label="estimate (first pose on truth)")
        odo_path = run_file(r, "dataset/odometry.txt")
        if odo_path:
            _, p_odo, _ = read_tum(odo_path)
            if len(p_odo):
                ax.plot(p_odo[:, 0], p_odo[:, 1], "b:", lw=1.0, label="odometry (base)")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(run_title(r), fontsize=7)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=7)
    rep.figure(fig, "trajectories.png", "top-view trajectories")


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


def map_error_plots(rep, ok):
    runs, available = map_error_runs(ok)
    if not runs:
        rep.add("No result/map_error.ply in the runs: no map error pictures (runs made before "
                "`rgbdlab evaluate` wrote it, or maps that were not scored).")
        rep.add()
        return
    rep.add("Map points seen from above (world x-y, z up), coloured by their distance to the true "
            "surface (`result/map_error.ply`, after the map alignment the map score uses), clipped "
            "at %g cm; the worst points are drawn last, on top. The black line is the true camera "
            "path. One run per scenario and pipeline at the first and the middle matrix point." %
            MAP_ERROR_CLIP_CM)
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
        ax.set_title(run_title(r), fontsize=7)
        ax.grid(alpha=0.3)
        name = "map_error_" + "".join(ch if ch.isalnum() or ch in "._-" else "_"
                                      for ch in r["run_id"]) + ".png"
        rep.figure(fig, name, "map error, top view: " + r["run_id"])
        tau_cm = 100.0 * (number(r.get("map_tau_m")) or 0.05)
        body.append([r["run_id"], len(d_cm), fmt(float(np.median(d_cm)) if len(d_cm) else None),
                     fmt(float(np.percentile(d_cm, 95)) if len(d_cm) else None),
                     fmt(100.0 * float(np.mean(d_cm <= tau_cm)) if len(d_cm) else None)])
    rep.table(["run", "points drawn", "median [cm]", "p95 [cm]", "within tau [%]"], body)
    if available > len(runs):
        rep.add("(%d more runs not drawn)" % (available - len(runs)))
        rep.add()


# ---------------------------------------------------------------------------------------------
# the back end: loop closures (result/loops.csv, metrics.json "loop_closures")

# an accepted closure the truth contradicts by more than this is drawn as false (the defaults of
# evaluate's loop_closures check, which counts metrics.json's "false")
LOOP_FALSE_TRANSLATION_M = 0.10
LOOP_FALSE_ROTATION_DEG = 5.0
MAX_LOOP_PANELS = 6
# a relative change smaller than this is "about the same"
SAME_REL = 0.01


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


def nearest(stamps, t, max_diff=0.02):
    """Index of the stamp nearest t within max_diff, or None."""
    if len(stamps) == 0:
        return None
    k = int(np.clip(np.searchsorted(stamps, t), 0, len(stamps) - 1))
    best = min((c for c in (k - 1, k) if 0 <= c < len(stamps)), key=lambda c: abs(stamps[c] - t))
    return best if abs(stamps[best] - t) < max_diff else None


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


def fmt_count(v):
    return "n/a" if v is None else str(v)


def change(a, b, unit="", digits=4):
    """'a -> b unit (+x %)' for a value without and with the back end."""
    if a is None or b is None:
        return "%s -> %s%s" % (fmt(a, digits), fmt(b, digits), unit)
    if a == b:
        return "%s%s (unchanged)" % (fmt(a, digits), unit)
    rel = "" if a == 0 else " (%+.1f %%)" % (100.0 * (b - a) / abs(a))
    return "%s -> %s%s%s" % (fmt(a, digits), fmt(b, digits), unit, rel)


def direction(a, b, lower_is_better):
    """'better', 'worse' or 'about the same' for a change from a to b."""
    if a is None or b is None:
        return None
    if abs(b - a) <= SAME_REL * max(abs(a), abs(b), 1e-12):
        return "about the same"
    return "better" if (b < a) == lower_is_better else "worse"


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


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input", help="sweep folder (results.sqlite) or run folder")
    parser.add_argument("-o", "--output", required=True, help="report folder to write")
    args = parser.parse_args()

    if os.path.isfile(os.path.join(args.input, "results.sqlite")):
        name, keys, rows, meta = load_sweep(args.input)
        kind = "sweep"
    else:
        name, keys, rows, meta = load_run(args.input)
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
    for line in paper_tables.sections(name, ok):
        rep.add(line)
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
    rep.add("## Per-frame time")
    rep.add()
    frame_time_plot(rep, ok)
    rep.add("## Trajectories (top view)")
    rep.add()
    trajectory_plots(rep, ok)
    rep.add("## Map error (top view)")
    rep.add()
    map_error_plots(rep, ok)
    rep.write()
    print("report: wrote %s" % os.path.join(args.output, "report.md"))


if __name__ == "__main__":
    main()
