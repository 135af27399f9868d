#pragma once

/// Overlap between consecutive clouds, measured from truth: the share of a frame's noise-free
/// depth pixels that the previous frame also saw. Paper 001 estimated it on paper (Table 5.2 for
/// straight motion, Table 5.3 for turning); this measures it on the frames a run processed.
///
/// A pixel of the current frame overlaps when its 3D point, moved into the previous frame's
/// camera with the true poses, lies in front of that camera, projects inside its image, and
/// agrees there with the previous frame's truth depth (|z - z_prev| within a tolerance that
/// grows with range). A point hidden behind something nearer in the previous view (occluded),
/// or where the previous frame has no depth, does not overlap.

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::eval {

/// Parameters of CloudOverlap() and SequenceOverlap().
struct OverlapConfig {
  int pixel_stride = 4;  ///< Use every n-th pixel of the current frame in u and v [px]. @pre >= 1.
  /// Depth agreement: |z - z_prev| < max_depth_difference_m + relative_depth_difference * z [m].
  double max_depth_difference_m = 0.02;     ///< Constant part of the tolerance [m]. @pre > 0.
  double relative_depth_difference = 0.01;  ///< Part proportional to z [1]. @pre >= 0.
  double min_depth_m = 1e-3;  ///< Points closer than this to the previous camera are behind it
                              ///< [m]. @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(pixel_stride));
    a->Visit(RGBDLAB_NVP(max_depth_difference_m));
    a->Visit(RGBDLAB_NVP(relative_depth_difference));
    a->Visit(RGBDLAB_NVP(min_depth_m));
  }
};

/// The share [0, 1] of the valid (depth > 0) pixels of `depth`, every `pixel_stride`-th in u and
/// v, that overlap `prev_depth` (see the file comment). The projected point is compared with the
/// previous depth at the nearest pixel centre and, when that disagrees, at the other three pixels
/// of the 2x2 block around it (a slanted surface changes depth from pixel to pixel).
/// Both images are noise-free truth in metres (0 = no return), in the camera of `K`.
/// @returns NaN when `depth` has no valid pixel.
/// @throws std::exception for an invalid config or an image that does not match `K`.
double CloudOverlap(const DepthImage& depth,
                    const Pose& T_world_camera,
                    const DepthImage& prev_depth,
                    const Pose& T_world_prev_camera,
                    const CameraIntrinsics& K,
                    const OverlapConfig& config = {});

/// Statistics of the overlaps of consecutive frames. Values are NaN when there is no pair.
struct OverlapStats {
  int pairs = 0;               ///< Pairs with an overlap (the first frame of a run has none).
  double mean = 0;             ///< [1]
  double min = 0;              ///< [1]
  double median = 0;           ///< numpy median [1]
  double max = 0;              ///< [1]
  std::vector<double> values;  ///< Overlap of frame i + 1 with frame i, per pair [1].
};

/// Summarises per-pair overlaps (NaN entries, frames without valid depth, are left out).
OverlapStats SummarizeOverlaps(const std::vector<double>& values);

/// Overlap of each frame with the one before it, for `T_world_camera.size()` frames whose truth
/// depth `load_depth(i)` returns (called once per frame, possibly from several threads at once).
/// Frames are loaded and compared in parallel, a bounded batch at a time.
/// @throws std::exception for an invalid config, or what `load_depth` throws.
OverlapStats SequenceOverlap(const std::vector<Pose>& T_world_camera,
                             const std::function<DepthImage(size_t)>& load_depth,
                             const CameraIntrinsics& K,
                             const OverlapConfig& config = {});

}  // namespace rgbdlab::eval
