#!/usr/bin/env python3
"""reports/paper000_claims.py: the turntable verdicts on rows whose answer is known by
construction."""

import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "reports"))
import paper000_claims  # noqa: E402


def rows(integrity, frame_ms, seeds=(0.0, 0.4, -0.4)):
    """Runs of the three inputs at the three speeds: integrity[pipe][rate] % and frame_ms[pipe]
    ms, each seed shifted by a small amount."""
    out = []
    for pipe in paper000_claims.FILTERS:
        for rate in paper000_claims.RATES:
            for d in seeds:
                out.append({"pipeline": "slam/configs/%s.yaml" % pipe,
                            "scenario": "scenes/scenarios/lab_turntable_%d.yaml" % rate,
                            "integrity": (integrity[pipe][rate] + d) / 100.0,
                            "map_precision": 0.9 + d / 100.0,
                            "timing_frame_ms_mean": frame_ms[pipe] + d,
                            "decisions_dropped_pct": frame_ms[pipe] / 10.0 + d})
    return out


PAPER_LIKE = {"rgbd_icp_raw": {45: 45, 30: 70, 15: 97}, "rgbd_icp_random": {45: 55, 30: 80, 15: 97},
              "rgbd_icp_bionic": {45: 60, 30: 90, 15: 98}}
SAME = {p: {45: 22.4, 30: 22.4, 15: 22.3} for p in paper000_claims.FILTERS}


def verdict(rs, starts):
    for claim, _, v in paper000_claims.turntable_claims(rs):
        if claim.startswith(starts):
            return v
    raise AssertionError("no claim starting with " + starts)


class TurntableClaims(unittest.TestCase):
    def test_paper_like_numbers_reproduce_the_integrity_claims(self):
        rs = rows(PAPER_LIKE, {"rgbd_icp_raw": 300, "rgbd_icp_random": 250, "rgbd_icp_bionic": 200})
        self.assertTrue(verdict(rs, "At 45 deg/s").startswith("reproduced"))
        self.assertTrue(verdict(rs, "Integrity rises").startswith("reproduced"))
        self.assertTrue(verdict(rs, "At 30 deg/s").startswith("reproduced"))
        self.assertTrue(verdict(rs, "The bionic filter greatly").startswith("reproduced"))

    def test_equal_inputs_are_not_reproduced(self):
        rs = rows(SAME, {p: 23500 for p in paper000_claims.FILTERS})
        v = verdict(rs, "At 30 deg/s")
        self.assertTrue(v.startswith("not reproduced"), v)
        self.assertIn("the same values in every seed", v)
        self.assertTrue(verdict(rs, "Integrity rises").startswith("not reproduced"))

    def test_a_gap_inside_the_seed_spread_is_not_resolved(self):
        close = {p: dict(v) for p, v in PAPER_LIKE.items()}
        close["rgbd_icp_bionic"][30] = close["rgbd_icp_random"][30] + 0.1
        rs = rows(close, {"rgbd_icp_raw": 300, "rgbd_icp_random": 250, "rgbd_icp_bionic": 200})
        self.assertTrue(verdict(rs, "At 30 deg/s").startswith("not resolved"))

    def test_one_seed_decides_no_order(self):
        rs = rows(PAPER_LIKE, {"rgbd_icp_raw": 300, "rgbd_icp_random": 250, "rgbd_icp_bionic": 200},
                  seeds=(0.0,))
        self.assertTrue(verdict(rs, "At 30 deg/s").startswith("not resolved"))
        self.assertIn("one seed", verdict(rs, "At 30 deg/s"))

    def test_no_runs_give_no_claims(self):
        self.assertEqual(paper000_claims.turntable_claims([]), [])


if __name__ == "__main__":
    unittest.main()
