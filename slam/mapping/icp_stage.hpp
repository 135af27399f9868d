#pragma once

/// One ICP configuration for the pipelines, with a choice of implementation.

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/registration/fast_icp.hpp"
#include "slam/registration/icp.hpp"

namespace rgbdlab::slam {

/// Parameters of AlignIcp(). In YAML the gates of `icp` sit beside `backend` (one flat mapping:
/// `icp: {backend: pcl, max_correspondence_m: 0.15, max_iterations: 500, ...}`).
struct IcpStageConfig {
  /// "pcl": AlignIcpPcl, PCL's point-to-point ICP (3DLM's and RGBDSLAM's); "fast": AlignIcpFast,
  /// rgbdlab's parallel ICP with the same gates.
  std::string backend = "pcl";
  IcpConfig icp;  ///< Gates and stopping rules (3DLM Table B.4).
  /// Error metric of the fast backend: "point_to_plane" or "point_to_point".
  std::string metric = "point_to_plane";
  int normal_neighbors = 10;  ///< Neighbours per target normal, fast point_to_plane [1]. @pre >= 3.
  /// Correspondence search of the fast backend: "kdtree" (exact nearest point, as PCL) or
  /// "projective" (among the target pixels around where a source point projects; needs a
  /// pipeline that keeps the target frame's depth image: rgbd_icp does, 3dlm does not).
  std::string association = "kdtree";
  int projective_window_px = 1;  ///< Half size of that pixel window [px]. @pre >= 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(backend));
    icp.Serialize(a);
    a->Visit(RGBDLAB_NVP(metric));
    a->Visit(RGBDLAB_NVP(normal_neighbors));
    a->Visit(RGBDLAB_NVP(association));
    a->Visit(RGBDLAB_NVP(projective_window_px));
  }
  /// The configuration AlignIcpFast() takes.
  FastIcpConfig fast() const {
    FastIcpConfig config;
    config.icp = icp;
    config.metric = metric;
    config.normal_neighbors = normal_neighbors;
    config.association = association;
    config.projective_window_px = projective_window_px;
    return config;
  }
};

/// Aligns `source` to `target` from `guess` (T_target_source) with the configured backend.
/// @throws std::exception if the config is invalid or asks for projective association (a
/// plain cloud has no pixels).
IcpResult AlignIcp(const PointCloud& source,
                   const PointCloud& target,
                   const Pose& guess,
                   const IcpStageConfig& config);

}  // namespace rgbdlab::slam
