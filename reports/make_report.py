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
point to the true surface (result/map_error.ply). Needs Python 3, numpy and matplotlib (Agg
backend); nothing else.
"""

import argparse
import csv
import json
import math
import os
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
    for sentence in findings(rows, ok, keys, num_keys, metrics):
        rep.add("- " + sentence)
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
