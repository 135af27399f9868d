#pragma once

// The fr2/desk reference pair in tests/data/eval_ref (TUM RGB-D, CC BY 4.0; see its README): the
// trajectories, the numbers TUM's scripts and evo print for them, and evo's association.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/types.hpp"
#include "evaluation/metrics/script_stamps.hpp"

namespace rgbdlab::eval::testing {

/// The folder of the reference data, relative to the repository root (the tests' working dir).
inline constexpr const char* kEvalRefDir = "tests/data/eval_ref";

/// The reference folder; its files are read by the tests, which fail when they are missing.
inline std::string EvalRefDir() {
  return kEvalRefDir;
}

/// expected.json's numbers for the fr2/desk pair; throws when the file is missing.
inline nlohmann::json LoadFr2DeskExpected() {
  std::ifstream in(std::string(kEvalRefDir) + "/expected.json");
  if (!in) throw std::runtime_error(std::string(kEvalRefDir) + "/expected.json: cannot open");
  return nlohmann::json::parse(in).at("tum_fr2_desk_ORB");
}

/// The KITTI odometry sequence 00 pair (ground truth and an ORB-SLAM2 estimate) in
/// ../shared/eval_ref/kitti beside the repository, or "" where it is absent. Its licence (CC
/// BY-NC-SA 3.0) keeps it out of the repository, so the checks of evo's metre-based RPE on it run
/// only where it is present.
inline std::string SharedKittiDir() {
  const std::string dir = "../shared/eval_ref/kitti";
  std::ifstream probe(dir + "/KITTI_00_gt.txt");
  return probe ? dir : "";
}

/// expected.json's numbers for the KITTI pair in ../shared/eval_ref.
inline nlohmann::json LoadSharedKittiExpected() {
  std::ifstream in("../shared/eval_ref/expected.json");
  if (!in) throw std::runtime_error("../shared/eval_ref/expected.json: cannot open");
  return nlohmann::json::parse(in).at("kitti_00_ORB");
}

/// Succeeds when `actual` rounds to `printed` at `decimals` decimals: it is within half a unit of
/// the last printed digit (plus a hair for the binary representation of `printed`).
inline ::testing::AssertionResult MatchesPrinted(double actual, double printed, int decimals) {
  const double half_unit = 0.5 * std::pow(10.0, -decimals);
  if (std::abs(actual - printed) <= half_unit * (1.0 + 1e-9)) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure()
         << actual << " does not print as " << printed << " with " << decimals << " decimals";
}

/// evo's associate_trajectories: each pose of the shorter trajectory (here the estimate) takes
/// the truth pose with the nearest float64 stamp (the first on a tie, as np.argmin), kept when at
/// most max_diff_s away; a truth pose may be taken twice. The pairs are restamped 0, 1, 2 ... s
/// so that ComputeAte pairs them one to one.
inline std::pair<Trajectory, Trajectory> AssociateLikeEvo(const Trajectory& gt,
                                                          const Trajectory& est,
                                                          double max_diff_s) {
  std::vector<double> gt_s(gt.size());
  for (size_t i = 0; i < gt.size(); ++i) gt_s[i] = ScriptSeconds(gt.stamps_ns[i]);
  Trajectory gt_matched;
  Trajectory est_matched;
  for (size_t j = 0; j < est.size(); ++j) {
    const double t = ScriptSeconds(est.stamps_ns[j]);
    const size_t hi = std::lower_bound(gt_s.begin(), gt_s.end(), t) - gt_s.begin();
    size_t best = hi < gt_s.size() ? hi : gt_s.size() - 1;
    if (hi > 0 && std::abs(gt_s[hi - 1] - t) <= std::abs(gt_s[best] - t)) best = hi - 1;
    if (std::abs(gt_s[best] - t) > max_diff_s) continue;
    const TimestampNs stamp_ns = static_cast<TimestampNs>(gt_matched.size()) * 1'000'000'000;
    gt_matched.Append(stamp_ns, gt.T_parent_body[best]);
    est_matched.Append(stamp_ns, est.T_parent_body[j]);
  }
  return {gt_matched, est_matched};
}

/// A trajectory as KITTI text: the 3x4 pose matrix row-major per line, 17 significant digits.
inline std::string KittiText(const Trajectory& trajectory) {
  std::string text;
  char number[32];
  for (const Pose& T : trajectory.T_parent_body) {
    const Eigen::Matrix<double, 3, 4> M = T.matrix().topRows<3>();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        std::snprintf(number, sizeof(number), "%.17g", M(r, c));
        text += number;
        text += (r == 2 && c == 3) ? '\n' : ' ';
      }
    }
  }
  return text;
}

}  // namespace rgbdlab::eval::testing
