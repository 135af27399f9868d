#pragma once

/// A runnable SLAM pipeline composed from one config (KISS-ICP's pipeline shape): frames in,
/// per-frame stats out, and at the end the trajectory and the map.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/mapping/frame_stats.hpp"
#include "slam/mapping/mapper_3dlm.hpp"
#include "slam/mapping/voxel_map.hpp"
#include "slam/odometry/rgbd_icp.hpp"

namespace rgbdlab::slam {

/// The whole pipeline in one YAML file (slam/configs/*.yaml). Only the section that `type` names
/// is used; both are validated, and both are written to RESULT/pipeline.yaml.
struct PipelineConfig {
  /// "rgbd_icp" (paper 000: feature guess + frame-to-frame ICP) or "3dlm" (paper 001: the
  /// localised mapper with its accept / reject / forced decision).
  std::string type = "rgbd_icp";
  RgbdIcpConfig rgbd_icp;        ///< Used when type is "rgbd_icp".
  Mapper3dlmConfig mapper_3dlm;  ///< Used when type is "3dlm".

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(type));
    a->Visit(RGBDLAB_NVP(rgbd_icp));
    a->Visit(RGBDLAB_NVP(mapper_3dlm));
  }
};

/// What a finished run has estimated.
struct Estimate {
  /// Poses of the camera that SensorFrame::depth is expressed in (the camera of the dataset's
  /// groundtruth.txt), in the "map" frame; one per processed (not skipped) frame.
  Trajectory trajectory;
  MapCloud map;  ///< Voxel centroids in the map frame, with colours where the frames had RGB.
};

/// Runs the pipeline that a PipelineConfig names, one frame at a time.
class Pipeline {
 public:
  /// Validates every nested config. @throws std::exception if one is invalid.
  explicit Pipeline(const PipelineConfig& config);
  ~Pipeline();
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  /// Processes one frame; FrameStats::time_ms is the wall time of this call (steady clock).
  /// @throws std::exception on input the pipeline cannot use (3dlm: a frame without pose prior).
  FrameStats Process(const SensorFrame& frame);

  /// The trajectory and map so far (the pipeline can go on afterwards).
  Estimate Finish() const;

  const PipelineConfig& config() const { return config_; }

 private:
  PipelineConfig config_;
  std::unique_ptr<RgbdIcpOdometry> rgbd_icp_;  // set when type is "rgbd_icp"
  std::unique_ptr<Mapper3dlm> mapper_3dlm_;    // set when type is "3dlm"
};

}  // namespace rgbdlab::slam
