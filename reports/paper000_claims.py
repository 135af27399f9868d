"""The claims of paper 000 (section III.C and the abstract) that the turntable study can test, each
with the measured numbers (mean ± std over seeds) and a verdict that says why.

paper_claims.py calls `turntable_claims(rows)` for paper000_turntable; rows are the ok runs of the
sweep (dicts with "pipeline", "scenario", "integrity", "map_precision", "decisions_dropped_pct",
"timing_frame_ms_mean"); it returns [claim, measured, verdict] rows. A claim is reproduced when the
paper's order holds and the gap exceeds the larger seed-to-seed standard deviation of the two
sides; not resolved when the gap is inside that spread; not reproduced when the order is the
opposite or a bound of the paper is missed; not testable here when the study has no runs for it.
Only the standard library is used.
"""

import csv
import math
import os

FILTERS = ["rgbd_icp_raw", "rgbd_icp_random", "rgbd_icp_bionic"]
NAMES = {"rgbd_icp_raw": "original", "rgbd_icp_random": "random", "rgbd_icp_bionic": "bionic"}
RATES = [45, 30, 15]


def _stem(path):
    return os.path.splitext(os.path.basename(path or ""))[0]


def _num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _values(rows, pipe, rate, key, scale=1.0):
    out = []
    for r in rows:
        if _stem(r.get("pipeline")) == pipe and _stem(r.get("scenario")).endswith("_%d" % rate):
            v = _num(r.get(key))
            if v is not None:
                out.append(v * scale)
    return out


def _stats(values):
    if not values:
        return None, None
    m = sum(values) / len(values)
    s = math.sqrt(sum((v - m) ** 2 for v in values) / len(values))
    return m, s


def _show(values, digits=3):
    m, s = _stats(values)
    if m is None:
        return "n/a"
    return "%.*g ± %.2g (n = %d)" % (digits, m, s, len(values))


def _order(better, worse, higher_is_better, what):
    """(verdict word, reason) for `better` beating `worse` beyond the seed spread."""
    (mb, sb), (mw, sw) = _stats(better), _stats(worse)
    gap = (mb - mw) if higher_is_better else (mw - mb)
    spread = max(sb, sw)
    if min(len(better), len(worse)) < 2:
        return "not resolved", "%s: %.3g with one seed, no spread to judge it by" % (what, gap)
    if sorted(better) == sorted(worse):
        return "not reproduced", "%s: the same values in every seed" % what
    if spread == 0.0 and gap <= 0.0:
        return "not reproduced", "%s: %s" % (
            what, "the same in every run" if gap == 0.0 else "the other way, by %.3g" % -gap)
    if gap > spread:
        return "reproduced", "%s: by %.3g, beyond the seed spread (%.2g)" % (what, gap, spread)
    if gap < -spread:
        return "not reproduced", "%s: the other way, by %.3g (seed spread %.2g)" % (
            what, -gap, spread)
    return "not resolved", "%s: they differ by %.3g, inside the seed spread (%.2g)" % (
        what, gap, spread)


def _bound(holds, reason):
    return ("reproduced" if holds else "not reproduced"), reason


def _verdict(checks):
    """The weakest of the checks' words, with the reasons of the checks that have it."""
    for word in ("not reproduced", "not resolved"):
        reasons = [reason for w, reason in checks if w == word]
        if reasons:
            return word + ": " + "; ".join(reasons)
    return "reproduced: " + "; ".join(reason for _, reason in checks)


def _claim(claim, measured, verdict):
    return [[claim, measured, verdict]]


def _processed(row):
    """Frames of a run's frames.csv that were processed (not dropped), or None without it."""
    path = os.path.join(row.get("_dir", ""), "result", "frames.csv")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return sum(1 for r in csv.DictReader(line for line in f if not line.startswith("#"))
                   if r.get("decision") != "dropped")


def _why(rows):
    """What the data shows when every run kept only its first frame, else ''."""
    processed = [_processed(r) for r in rows]
    if not processed or any(p is None or p > 1 for p in processed):
        return ""
    times = [v for v in (_num(r.get("timing_frame_ms_mean")) for r in rows) if v is not None]
    scans = [v / 30.0 for v in (_num(r.get("decisions_frames")) for r in rows) if v is not None]
    if not times or not scans:
        return ""
    return ("; why: every run processes its first frame only (%.3g s for that frame on the "
            "study's clock, against scans of %.2g to %.2g s at 30 Hz), so neither the speed nor "
            "the input filter can change what is kept" % (min(times) / 1000.0, min(scans),
                                                          max(scans)))


def turntable_claims(rows):
    have = {(p, r): _values(rows, p, r, "integrity", 100.0) for p in FILTERS for r in RATES}
    if not any(have.values()):
        return []
    out = []
    missing = "not testable here: the study has no runs of %s"
    why = _why(rows)

    def integ(p, r):
        return have[(p, r)]

    # III.C: at 45 deg/s only parts of the scene are captured, integrity about 50 %
    m45 = "; ".join("%s %s %%" % (NAMES[p], _show(integ(p, 45))) for p in FILTERS)
    if all(integ(p, 45) for p in FILTERS):
        raw = _stats(integ("rgbd_icp_raw", 45))[0]
        filt = min(_stats(integ(p, 45))[0] for p in FILTERS[1:])
        verdict = _verdict([_bound(raw < 50.0, "original %.3g %% (paper < 50 %%)" % raw),
                            _bound(filt > 50.0, "random and bionic at least %.3g %% (paper "
                                                "> 50 %%)" % filt)])
    else:
        verdict = missing % "45 deg/s"
    out += _claim("At 45 deg/s there is no time to register: integrity about 50 % (original "
                  "< 50 %, random and bionic > 50 %, Table II)", m45, verdict)

    # III.C: integrity rises as the speed falls, > 95 % at 15 deg/s for all three
    checks, shown = [], []
    for p in FILTERS:
        if not (integ(p, 45) and integ(p, 15)):
            continue
        shown.append("%s: %s" % (NAMES[p], " / ".join(
            "%s %s" % (r, _show(integ(p, r))) for r in RATES if integ(p, r))))
        checks.append(_order(integ(p, 15), integ(p, 45), True,
                             "%s's integrity at 15 over 45 deg/s" % NAMES[p]))
        m15 = _stats(integ(p, 15))[0]
        checks.append(_bound(m15 > 95.0, "%s %.3g %% at 15 deg/s (paper > 95 %%)" % (NAMES[p],
                                                                                     m15)))
    out += _claim("Integrity rises as the turning slows; at 15 deg/s it is above 95 % for all "
                  "three inputs (Table II)", "integrity [%] at deg/s " + "; ".join(shown),
                  _verdict(checks) if checks else missing % "15 and 45 deg/s")

    # III.C: at 30 deg/s the bionic filter keeps the most (90 / 80 / 70 %)
    if all(integ(p, 30) for p in FILTERS):
        checks = [_order(integ("rgbd_icp_bionic", 30), integ(p, 30), True,
                         "bionic's integrity over %s's" % NAMES[p]) for p in FILTERS[:2]]
        verdict = _verdict(checks)
    else:
        verdict = missing % "30 deg/s"
    out += _claim("At 30 deg/s the bionic filter's integrity is greater than the other two "
                  "(90 / 80 / 70 %, Table II)",
                  "; ".join("%s %s %%" % (NAMES[p], _show(integ(p, 30))) for p in FILTERS),
                  verdict)

    # abstract and III.C: the bionic filter improves the real-time performance (less time per
    # frame, so fewer frames lost)
    times = {p: sum((_values(rows, p, r, "timing_frame_ms_mean") for r in RATES), [])
             for p in FILTERS}
    drops = {p: sum((_values(rows, p, r, "decisions_dropped_pct") for r in RATES), [])
             for p in FILTERS}
    if all(times.values()):
        checks = [_order(times["rgbd_icp_bionic"], times[p], False,
                         "bionic's frame time [ms] below %s's" % NAMES[p]) for p in FILTERS[:2]]
        checks += [_order(drops["rgbd_icp_bionic"], drops[p], False,
                          "bionic's dropped share [%%] below %s's" % NAMES[p])
                   for p in FILTERS[:2]]
        verdict = _verdict(checks)
    else:
        verdict = missing % "the three inputs"
    out += _claim("The bionic filter greatly improves the real-time performance of RGBD SLAM "
                  "(abstract; less time per registration, fewer frames lost)",
                  "frame time [ms] " + "; ".join("%s %s" % (NAMES[p], _show(times[p]))
                                                 for p in FILTERS) +
                  "; dropped [%] " + "; ".join("%s %s" % (NAMES[p], _show(drops[p]))
                                               for p in FILTERS) + " (all speeds)", verdict)

    # III.C: articulation average / good / distinction
    prec = {p: sum((_values(rows, p, r, "map_precision") for r in RATES), []) for p in FILTERS}
    if all(prec.values()):
        checks = [_order(prec["rgbd_icp_bionic"], prec["rgbd_icp_random"], True,
                         "bionic's precision over random's"),
                  _order(prec["rgbd_icp_random"], prec["rgbd_icp_raw"], True,
                         "random's precision over the original's")]
        verdict = _verdict(checks) + " (on map precision, the stand-in for articulation, which "\
            "the paper does not define)"
    else:
        verdict = missing % "the three inputs"
    out += _claim("The scans are sharpest with the bionic filter: articulation average / good / "
                  "distinction (Table II)",
                  "map precision " + "; ".join("%s %s" % (NAMES[p], _show(prec[p], 4))
                                               for p in FILTERS) + " (all speeds)", verdict)
    return [[c, m, v if v.startswith("reproduced") else v + why] for c, m, v in out]
