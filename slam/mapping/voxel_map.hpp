#pragma once

/// The voxel map: one centroid and one mean colour per occupied voxel (KISS-ICP's VoxelHashMap
/// shape, on an open-addressing hash table of our own; 3DLM's 2 cm map voxel grid).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// An 8-bit colour (red, green, blue); the same type as io::PlyColor.
using Rgb8 = Eigen::Matrix<std::uint8_t, 3, 1>;

/// Parameters of VoxelMap.
struct VoxelMapConfig {
  double voxel_size_m =
      0.02;  ///< Edge of the cubic voxels [m] (3DLM 4.2.5, "Final Process"). @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(voxel_size_m));
  }
};

/// Points of a map with optional colours, in the map frame.
struct MapCloud {
  PointCloud points;         ///< Map frame [m].
  std::vector<Rgb8> colors;  ///< Empty, or one per point.
};

/// Hash of an integer voxel coordinate (a 64-bit mix of the three components).
struct VoxelKeyHash {
  std::size_t operator()(const Eigen::Vector3i& key) const;
};

/// A sparse voxel grid over the map frame. Each occupied voxel keeps the sum and count of the
/// points that fell into it, and of their colours, so its centroid is the mean of every point
/// ever inserted there: after each Insert() the map equals a voxel-grid filter (pcl::VoxelGrid
/// semantics) of all inserted points, which is 3DLM's "re-voxelize the map at 2 cm after each
/// insertion" without re-filtering the whole map.
class VoxelMap {
 public:
  /// Most voxels a map holds: about 200 bytes each with its share of the hash table, so 1.7 GB
  /// (docs/bad_input.md). A 2 cm map of the 30 m corridor holds about a million.
  static constexpr std::size_t kMaxVoxels = std::size_t{1} << 23;

  /// @param max_voxels the most voxels this map may hold (kMaxVoxels; tests give less).
  /// @throws std::exception if the config is invalid or max_voxels is not in [1, kMaxVoxels].
  explicit VoxelMap(const VoxelMapConfig& config = {}, std::size_t max_voxels = kMaxVoxels);

  /// Moves camera-frame points into the map frame with T_map_camera and adds them to their
  /// voxels. Voxel (i, j, k) holds the points with floor(p_map / voxel_size_m) = (i, j, k).
  /// Non-finite points, and points beyond 2^30 voxels from the origin, are ignored.
  /// @param colors empty, or one colour per point.
  /// @throws std::exception if colors is neither empty nor of points' size; std::length_error
  ///         naming VoxelMapConfig::voxel_size_m before the map would hold more than max_voxels
  ///         (it then keeps the voxels this call added before).
  void Insert(const PointCloud& points_camera,
              const std::vector<Rgb8>& colors,
              const Pose& T_map_camera);

  /// Re-bins the map into voxels of a new size: each old voxel moves, with its sums, into the new
  /// voxel that holds its centroid, so the result is the voxel-grid filter of all inserted points
  /// at the new size (exactly, when the new size is a whole multiple of the old one). With the
  /// current size nothing changes. @pre voxel_size_m > 0 (throws otherwise).
  void Revoxelize(double voxel_size_m);

  /// The centroid (and mean colour) of every voxel, ordered by voxel coordinate (z, then y, then
  /// x), so the output does not depend on hashing. Colours are empty when no inserted point had
  /// one; a voxel whose points had none gets mid grey.
  MapCloud Export() const;

  /// Number of occupied voxels.
  std::size_t size() const { return voxels_.size(); }
  bool empty() const { return voxels_.empty(); }
  void Clear();
  const VoxelMapConfig& config() const { return config_; }

 private:
  struct Voxel {
    Eigen::Vector3i key = Eigen::Vector3i::Zero();      // its voxel coordinate
    Eigen::Vector3d sum_m = Eigen::Vector3d::Zero();    // sum of the points [m]
    Eigen::Vector3d sum_rgb = Eigen::Vector3d::Zero();  // sum of their colours
    std::int64_t count = 0;
    std::int64_t color_count = 0;
  };
  // a slot of the hash table: a key and its voxel's index in voxels_ (-1: empty)
  struct Slot {
    Eigen::Vector3i key = Eigen::Vector3i::Zero();
    std::int32_t index = -1;
  };

  // false when p is non-finite or too far out for an int key
  bool KeyOf(const Eigen::Vector3d& p_map, double voxel_size_m, Eigen::Vector3i* key) const;
  // where the search for `key` starts in slots_ (before the mask)
  static std::size_t FirstSlot(const Eigen::Vector3i& key);
  // the voxel of `key`, added empty if it is new
  Voxel& FindOrAdd(const Eigen::Vector3i& key);
  // doubles the table and re-enters every key
  void Grow();
  // the error of a map that would pass max_voxels_
  [[noreturn]] void ThrowFull() const;

  VoxelMapConfig config_;
  std::size_t max_voxels_ = kMaxVoxels;
  // the voxels in the order they were first hit; a flat table of slots (linear probing, a
  // power-of-two size, at most half full) finds them: one allocation per doubling instead of one
  // per voxel, and a probe reads one cache line (std::unordered_map took 15% of a frame)
  std::vector<Voxel> voxels_;
  std::vector<Slot> slots_;
};

}  // namespace rgbdlab::slam
