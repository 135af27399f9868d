#pragma once

/// What a pipeline reports for every input frame: one row of RESULT/frames.csv (INTERFACE.md).

#include <cstdint>

#include "core/types.hpp"

namespace rgbdlab::slam {

/// What became of one input frame.
enum class FrameDecision {
  kAccepted,  ///< Registered well enough (3DLM: fitness below the threshold) and used.
  kRejected,  ///< Registration was not good enough; the frame was left out of the map.
  kForced,    ///< Inserted at its prior pose after too many rejections in a row (3DLM 4.2.5).
  kSkipped,   ///< Not processed: no usable points, or nothing to register it with.
  kDropped,   ///< Never given to the pipeline (`rgbdlab run --realtime` while it was busy).
};

/// The word frames.csv uses: "accepted", "rejected", "forced", "skipped" or "dropped".
const char* ToString(FrameDecision decision);

/// The work a frame cost, counted (not timed) so that the same input gives the same counts on any
/// machine: evaluation/run's modelled clock charges each count a unit cost. Every count is >= 0.
struct WorkCounts {
  std::int64_t pixels = 0;         ///< Depth pixels back-projected (every cloud and target made).
  std::int64_t filter_points = 0;  ///< Points into the filters that look at each point alone.
  /// Points whose neighbourhood was searched: outlier removal, MLS, normals and FPFH.
  std::int64_t neighbour_searches = 0;
  /// Source points paired by projecting them into the target image, summed over iterations.
  std::int64_t projective_pairs = 0;
  /// Source points paired by a nearest-neighbour search, summed over iterations (k-d tree ICP).
  std::int64_t searched_pairs = 0;
  std::int64_t keypoints = 0;               ///< ORB keypoints detected.
  std::int64_t descriptor_comparisons = 0;  ///< Keypoints of the frame times of the keyframe.
  /// Feature matches scored by RANSAC: its hypotheses times the matches each one tests.
  std::int64_t ransac_tests = 0;
  std::int64_t map_points = 0;       ///< Points inserted into the map.
  std::int64_t loop_candidates = 0;  ///< Loop closures the back end tried.

  WorkCounts& operator+=(const WorkCounts& other);
};

/// Per-frame diagnostics; -1 means "not computed" (Ceres's Summary convention).
struct FrameStats {
  std::uint64_t index = 0;   ///< SensorFrame::index.
  TimestampNs stamp_ns = 0;  ///< SensorFrame::stamp_ns.
  FrameDecision decision = FrameDecision::kSkipped;
  double fitness = -1.0;  ///< Fitness of the registration the decision used [m^2].
  int iterations = -1;    ///< ICP iterations of that registration [1].
  int points_in = -1;     ///< Points back-projected from the depth image [1].
  int points_used = -1;   ///< Points of the filtered cloud given to registration [1].
  double time_ms = -1.0;  ///< Wall time of the frame, steady clock [ms]; reported only.
  int loop_closures = 0;  ///< Loop closures the back end accepted at this frame [1].
  /// RANSAC inliers of the frame's feature match to the keyframe (rgbd_icp; -1 without one);
  /// kept in memory, not written to frames.csv.
  int feature_inliers = -1;
  WorkCounts work;  ///< What processing the frame did (none for a dropped frame); in memory only.
};

}  // namespace rgbdlab::slam
