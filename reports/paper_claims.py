"""The paper's claims that a study can test, each with the measured numbers and a verdict:
reproduced, partly, not reproduced, or not testable here, with the reason the data shows.

make_report.py calls `section(name, ok_rows)` after the paper's tables; it returns markdown lines
(empty for a study without claims here). Verdicts compare means with their spread over seeds: a
difference inside the spread decides nothing."""

from paper000_claims import turntable_claims
from paper_tables import (
    P001_TESTS,
    fmt,
    frames,
    matrix_value,
    mean_std,
    ms,
    num,
    pair_error,
    stem,
    table,
)

FILTERS = (("rgbd_icp_raw", "raw"), ("rgbd_icp_random", "random"), ("rgbd_icp_bionic", "bionic"))


def lowest_verdict(values, best, what):
    """Verdict on "`best` has the lowest `what`": values maps a name to its list over seeds."""
    stats = {k: mean_std(v) for k, v in values.items() if mean_std(v)[0] is not None}
    if best not in stats or len(stats) < 2:
        return "not testable here: no runs of every filter"
    m_best, s_best = stats[best]
    others = {k: ms_ for k, ms_ in stats.items() if k != best}
    runner, (m_run, s_run) = min(others.items(), key=lambda kv: kv[1][0])
    if m_best < m_run:
        if m_run - m_best > max(s_best, s_run):
            return "reproduced: %s has the lowest %s" % (best, what)
        return ("not resolved: %s has the lowest mean %s, but its lead over %s (%s) is inside "
                "the spread of the seeds" % (best, what, runner, fmt(m_run - m_best)))
    if m_best - m_run > max(s_best, s_run):
        return "not reproduced: %s has a lower %s than %s" % (runner, what, best)
    return ("not reproduced: %s's mean %s is above %s's (the difference is inside the spread "
            "of the seeds)" % (best, what, runner))


def by_filter(rows, value):
    out = {}
    for pipe, name in FILTERS:
        sel = [r for r in rows if stem(r.get("pipeline")) == pipe]
        if sel:
            out[name] = [value(r) for r in sel]
    return out


def measured(values, unit=""):
    return "; ".join("%s %s%s" % (k, ms(v), unit) for k, v in values.items())


def second_frame(row, column):
    fr = frames(row)
    return num(fr[1].get(column)) if len(fr) >= 2 else None


def rotation_error_pct(row):
    true_deg, err_deg, _ = pair_error(row)
    return 100.0 * err_deg / true_deg if true_deg else None


def paper000_static(rows):
    time = by_filter(rows, lambda r: (second_frame(r, "time_ms") or 0.0) / 1000.0)
    iterations = by_filter(rows, lambda r: second_frame(r, "iterations"))
    error = by_filter(rows, rotation_error_pct)
    return [
        ["the bionic filter registers faster than random and raw (Table I: 53.0 / 66.4 / 72.1 s)",
         measured(time, " s"), lowest_verdict(time, "bionic", "time") +
         " (wall-clock time of this machine)"],
        ["the bionic filter needs fewer ICP iterations (21 / 26 / 29)", measured(iterations),
         lowest_verdict(iterations, "bionic", "iteration count")],
        ["the bionic filter is more accurate (percentage error 1.11 / 1.30 / 1.41)",
         measured(error, " %"), lowest_verdict(error, "bionic", "rotation error")],
    ]


def trouble_pct(row):
    """Frames the front end rejected, forced or dropped [%]: the nearest measure of the paper's
    "jumps out and interrupts mapping"."""
    parts = [num(row.get("decisions_%s_pct" % k)) for k in ("rejected", "forced", "dropped")]
    return sum(p for p in parts if p is not None)


def paper000_global(rows):
    front = [r for r in rows if stem(r.get("pipeline")).startswith("rgbd_icp_")]
    trouble = by_filter(front, trouble_pct)
    verdict = lowest_verdict(trouble, "bionic", "share of rejected, forced and dropped frames")
    if trouble and all(mean_std(v)[0] == mean_std(next(iter(trouble.values())))[0]
                       for v in trouble.values()):
        verdict = ("not reproduced: every filter makes the same decisions, so none jumps out "
                   "more than another")
    ate = by_filter(front, lambda r: num(r.get("ate_rmse_m")))
    return [
        ["with raw and random input RGBD SLAM often jumps out and interrupts mapping, with the "
         "bionic filter it runs smoothly (Fig. 13, no numbers)",
         "rejected + forced + dropped: " + measured(trouble, " %"), verdict],
        ["(implied) the bionic filter tracks best round the lab", "ATE: " + measured(ate, " m"),
         lowest_verdict(ate, "bionic", "ATE")],
    ]


def forced_share(row):
    """p_Ti of paper 001: forced clouds among the clouds in the map (accepted + forced) [%]."""
    a, f = num(row.get("decisions_accepted_pct")), num(row.get("decisions_forced_pct"))
    return 100.0 * f / (a + f) if a is not None and f is not None and a + f > 0 else None


def p001_value(rows, pipe, test, value):
    v, w, f = P001_TESTS[test]
    sel = [r for r in rows if stem(r.get("pipeline")) == pipe
           and matrix_value(r, "robot.max_linear_mps") == v
           and matrix_value(r, "robot.max_angular_dps") == w
           and matrix_value(r, "sensor.acquisition_hz") == f]
    return mean_std([value(r) for r in sel])[0]


def pair_claim(rows, pairs, paper_means, expect_negative):
    """Differences p(first) - p(second) of forced shares over the corresponding tests, per
    pipeline, against the paper's mean difference; the claim holds where every difference has
    the expected sign."""
    texts, signs, all_zero = [], [], True
    for pipe, label in (("3dlm_sacia_icp", "SAC-IA + ICP"), ("3dlm_icp", "ICP")):
        diffs = []
        for a, b in pairs:
            pa, pb = p001_value(rows, pipe, a, forced_share), p001_value(rows, pipe, b, forced_share)
            if pa is not None and pb is not None:
                diffs.append(pa - pb)
                all_zero = all_zero and pa == 0 and pb == 0
        if not diffs:
            continue
        m = sum(diffs) / len(diffs)
        texts.append("%s: %s (mean %s; paper %s)" % (
            label, ", ".join(fmt(d, 2) for d in diffs), fmt(m, 2), paper_means[pipe]))
        signs.append((all(d < 0 for d in diffs) if expect_negative else all(d > 0 for d in diffs),
                      m < 0 if expect_negative else m > 0))
    if not signs:
        return "n/a", "not testable here: no runs of these tests"
    if all_zero:
        return "; ".join(texts), ("not testable here: no run forced a cloud (the localizer's "
                                  "prior leaves ICP little to fix)")
    if all(every for every, _ in signs):
        verdict = "reproduced: every corresponding test differs in the paper's direction"
    elif all(mean for _, mean in signs):
        verdict = "partly: the mean differs in the paper's direction, not every test"
    else:
        verdict = "not reproduced: the mean difference has the other sign or none"
    return "; ".join(texts), verdict


def paper001_3dlm(rows):
    out = []
    f_text, f_verdict = pair_claim(rows, (("T1", "T5"), ("T2", "T6"), ("T3", "T7"), ("T4", "T8")),
                                   {"3dlm_sacia_icp": 7.8, "3dlm_icp": 11.5}, False)
    out.append(["a faster acquisition (2 fps) forces fewer clouds than 1 fps in every "
                "corresponding test (Table 5.7: p(f1) - p(f2))", f_text, f_verdict])
    v_text, v_verdict = pair_claim(rows, (("T1", "T2"), ("T3", "T4"), ("T5", "T6"), ("T7", "T8")),
                                   {"3dlm_sacia_icp": -7.8, "3dlm_icp": -12.7}, True)
    out.append(["a slower rover forces fewer clouds in every corresponding test (Table 5.12: "
                "p(v1) - p(v2))", v_text, v_verdict])
    r_text, _ = pair_claim(rows, (("T1", "T3"), ("T2", "T4"), ("T5", "T7"), ("T6", "T8")),
                           {"3dlm_sacia_icp": -0.7, "3dlm_icp": -0.4}, True)
    out.append(["the rotational speed limit has no clear influence (Table 5.9: p(w1) - p(w2) "
                "-0.7 / -0.4, and v_Rot seldom exceeds 10 deg/s)", r_text,
                "not testable as a claim: the paper draws no conclusion; the differences are "
                "listed"])
    diffs, every = [], True
    for test in P001_TESTS:
        s = p001_value(rows, "3dlm_sacia_icp", test, forced_share)
        i = p001_value(rows, "3dlm_icp", test, forced_share)
        if s is not None and i is not None:
            diffs.append(s - i)
            every = every and s < i
    if diffs:
        m = sum(diffs) / len(diffs)
        verdict = ("reproduced: fewer forced clouds in every test" if every else
                   "partly: fewer on average, not in every test" if m < 0 else
                   "not reproduced: SAC-IA + ICP forces as many clouds or more")
        if all(d == 0 for d in diffs):
            verdict = "not reproduced: both registrations make the same decisions in every test"
        out.append(["SAC-IA + ICP forces fewer clouds than ICP alone in every test (mean "
                    "difference -4.1 %, std 3.4)", "p(SAC-IA + ICP) - p(ICP): %s (mean %s)" % (
                        ", ".join(fmt(d, 2) for d in diffs), fmt(m, 2)), verdict])
    return out


CLAIMS = {"paper000_static": paper000_static, "paper000_global": paper000_global,
          "paper000_turntable": turntable_claims, "paper001_3dlm": paper001_3dlm}


def section(name, ok_rows):
    """Markdown lines: the claims of the paper that the study `name` tests, with verdicts."""
    fn = CLAIMS.get(name)
    rows = fn(ok_rows) if fn else []
    if not rows:
        return []
    return (["### The paper's claims", "",
             "Each claim of the paper that this study can test, what was measured (mean ± std "
             "over seeds where there are several) and the verdict. A difference inside the "
             "spread of the seeds decides nothing.", ""] +
            table(["claim", "measured", "verdict"], rows))
