#!/usr/bin/env python3
"""reports/paper_claims.py: each verdict rule on rows whose answer is known by construction."""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "reports"))
import paper_claims  # noqa: E402
from paper_tables import P001_TESTS  # noqa: E402


def p001_rows(forced):
    """Rows of paper 001's 16 runs with forced[pipe][test] % forced and the rest accepted."""
    rows = []
    for pipe in ("3dlm_icp", "3dlm_sacia_icp"):
        for test, (v, w, f) in P001_TESTS.items():
            rows.append({"pipeline": "slam/configs/%s.yaml" % pipe, "robot.max_linear_mps": v,
                         "robot.max_angular_dps": w, "sensor.acquisition_hz": f,
                         "decisions_accepted_pct": 100.0 - forced[pipe][test],
                         "decisions_forced_pct": forced[pipe][test]})
    return rows


def paper_like():
    """Forced shares that follow every claim: fewer at 2 fps, fewer when slow, fewer with
    SAC-IA."""
    out = {}
    for pipe, base in (("3dlm_icp", 6.0), ("3dlm_sacia_icp", 4.0)):
        out[pipe] = {}
        for test, (v, w, f) in P001_TESTS.items():
            out[pipe][test] = base + (6.0 if v > 0.15 else 0.0) - (3.0 if f > 1.5 else 0.0)
    return out


def verdict(rows, starts):
    for claim, _, v in paper_claims.paper001_3dlm(rows):
        if claim.startswith(starts):
            return v
    raise AssertionError("no claim starting with " + starts)


class Paper001Claims(unittest.TestCase):
    def test_shares_that_follow_the_paper_reproduce_it(self):
        rows = p001_rows(paper_like())
        self.assertTrue(verdict(rows, "a faster acquisition").startswith("reproduced"))
        self.assertTrue(verdict(rows, "a slower rover").startswith("reproduced"))
        self.assertTrue(verdict(rows, "SAC-IA + ICP forces fewer").startswith("reproduced"))

    def test_one_pair_the_other_way_is_partly_and_all_the_other_way_is_not(self):
        forced = paper_like()
        forced["3dlm_icp"]["T5"] = forced["3dlm_icp"]["T1"] + 1.0  # 2 fps worse in one pair
        self.assertTrue(verdict(p001_rows(forced), "a faster acquisition").startswith("partly"))
        for pipe in forced:
            for a, b in (("T1", "T5"), ("T2", "T6"), ("T3", "T7"), ("T4", "T8")):
                forced[pipe][a], forced[pipe][b] = forced[pipe][b], forced[pipe][a] + 1.0
        self.assertTrue(verdict(p001_rows(forced), "a faster acquisition")
                        .startswith("not reproduced"))

    def test_no_forced_cloud_anywhere_is_not_testable(self):
        zero = {p: {t: 0.0 for t in P001_TESTS} for p in ("3dlm_icp", "3dlm_sacia_icp")}
        self.assertTrue(verdict(p001_rows(zero), "a slower rover").startswith("not testable"))
        self.assertTrue(verdict(p001_rows(zero), "SAC-IA + ICP forces fewer")
                        .startswith("not reproduced: both"))


class LowestVerdict(unittest.TestCase):
    def test_a_lead_beyond_the_spread_reproduces_and_one_inside_decides_nothing(self):
        clear = {"raw": [3.0, 3.1], "random": [2.0, 2.1], "bionic": [1.0, 1.1]}
        self.assertTrue(paper_claims.lowest_verdict(clear, "bionic", "time")
                        .startswith("reproduced"))
        close = {"raw": [3.0, 3.1], "random": [1.1, 1.9], "bionic": [1.0, 1.8]}
        self.assertTrue(paper_claims.lowest_verdict(close, "bionic", "time")
                        .startswith("not resolved"))
        worse = {"raw": [1.0, 1.1], "random": [2.0, 2.1], "bionic": [3.0, 3.1]}
        self.assertTrue(paper_claims.lowest_verdict(worse, "bionic", "time")
                        .startswith("not reproduced: raw"))


if __name__ == "__main__":
    unittest.main()
