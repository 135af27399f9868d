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
};

}  // namespace rgbdlab::slam
