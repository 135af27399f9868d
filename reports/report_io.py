#!/usr/bin/env python3
"""What every section of a report reads and computes: sweep and run folders, result files
(TUM trajectories, frames.csv, PLY), numbers and their formatting, SE(3) alignment and pose
association, the Report being written and the grouping of runs. Used by make_report.py and
backend_report.py."""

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

MAX_TABLE_ROWS = 200  # at most this many rows a table
# a relative change smaller than this is "about the same"
SAME_REL = 0.01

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


def load_json(path):
    """The JSON document at path; a malformed one raises ValueError naming the path."""
    with open(path) as f:
        try:
            return json.load(f)
        except ValueError as e:
            raise ValueError("%s: not valid JSON: %s" % (path, e)) from None


def load_run(run_dir):
    path = find_metrics(run_dir)
    if path is None:
        sys.exit("make_report.py: %s: no result/metrics.json or metrics.json" % run_dir)
    row = flatten(load_json(path))
    row.update({"run_id": os.path.basename(os.path.normpath(run_dir)), "status": "ok",
                "message": "", "_dir": run_dir, "seed": None})
    info_path = os.path.join(run_dir, "run.json")
    if os.path.isfile(info_path):
        info = load_json(info_path)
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


def nearest(stamps, t, max_diff=0.02):
    """Index of the stamp nearest t within max_diff, or None."""
    if len(stamps) == 0:
        return None
    k = int(np.clip(np.searchsorted(stamps, t), 0, len(stamps) - 1))
    best = min((c for c in (k - 1, k) if 0 <= c < len(stamps)), key=lambda c: abs(stamps[c] - t))
    return best if abs(stamps[best] - t) < max_diff else None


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
