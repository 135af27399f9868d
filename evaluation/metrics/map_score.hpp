#pragma once

/// Map scoring against the true surface: accuracy (map points to surface), precision, recall
/// (completeness of the observed surface, the papers' "integrity") and F-score at a threshold tau.
///
/// The steps are separate so that each can be checked and reused:
///   1. SampleSurface(): points on the true static surface at a fixed spacing;
///   2. MarkObservedInView() / MarkObservedWhere(): which of them the true camera saw;
///   3. ScoreMap(): distances from map points to the surface (Embree closest-point queries) and
///      from observed samples to the map (a k-d tree), and the scores.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::eval {

/// The true surface as a triangle mesh in the world frame, with an object id per triangle.
struct SurfaceMesh {
  std::vector<Eigen::Vector3f> vertices;   ///< Vertex positions [m], world frame.
  std::vector<Eigen::Vector3i> triangles;  ///< Three vertex indices per triangle.
  std::vector<int> object_ids;             ///< One per triangle; empty means all 0.
  std::vector<int> dynamic_object_ids;     ///< Ids of the objects that move (people, doors).

  /// Returns whether triangle `t` belongs to a dynamic object.
  bool IsDynamic(size_t t) const;
};

/// Parameters of SampleSurface().
struct SurfaceSamplingConfig {
  double spacing_m = 0.01;       ///< Distance between neighbouring samples [m]. @pre > 0.
  bool include_dynamic = false;  ///< Also sample the triangles of dynamic objects.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(spacing_m));
    a->Visit(RGBDLAB_NVP(include_dynamic));
  }
};

/// Points on the surface and the triangle each lies on.
struct SurfaceSamples {
  PointCloud points_world;        ///< [m], world frame.
  std::vector<int> triangle_ids;  ///< Index into SurfaceMesh::triangles of each point.
};

/// Samples the surface uniformly and deterministically: each triangle gets a square lattice of
/// `spacing_m` laid along its longest edge, clipped to the triangle; a triangle too small for a
/// lattice point gets its centroid once the areas of such triangles add up to one lattice cell.
/// @throws std::exception for an invalid config or a vertex index out of range.
SurfaceSamples SampleSurface(const SurfaceMesh& mesh, const SurfaceSamplingConfig& config = {});

/// Parameters of MarkObservedInView().
struct ObservationConfig {
  double max_depth_difference_m = 0.02;  ///< Largest |depth - z| of a seen sample [m]. @pre > 0.
  double min_range_m = 0.0;              ///< Samples closer than this are not seen [m]. @pre >= 0.
  double max_range_m = 10.0;  ///< Samples farther than this are not seen [m]. @pre > min.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(max_depth_difference_m));
    a->Visit(RGBDLAB_NVP(min_range_m));
    a->Visit(RGBDLAB_NVP(max_range_m));
  }
};

/// Bounding spheres of runs of consecutive samples (a lattice row of SampleSurface() is such a
/// run), so that a view can pass over the runs it cannot see.
struct SampleChunks {
  static constexpr size_t kSize = 64;    ///< Samples per chunk; the last may hold fewer.
  std::vector<Eigen::Vector3d> centers;  ///< World frame [m].
  std::vector<double> radii;             ///< [m]
};

/// Bounds the samples, kSize at a time, in order.
SampleChunks ChunkSamples(const PointCloud& samples_world);

/// Marks the samples that one noise-free truth frame saw: those that project into the image at a
/// pixel (nearest pixel centre) whose depth is within `max_depth_difference_m` of the sample's z.
/// `observed` has one entry per sample (resized with zeros if empty); entries are only set to 1.
/// `chunks` are ChunkSamples(samples_world), computed once for many views.
/// @throws std::exception for an invalid config, a depth image that does not match `K`, or
/// chunks that do not match the samples.
void MarkObservedInView(const PointCloud& samples_world,
                        const SampleChunks& chunks,
                        const DepthImage& truth_depth,
                        const CameraIntrinsics& K,
                        const Pose& T_world_camera,
                        const ObservationConfig& config,
                        std::vector<std::uint8_t>* observed);

/// The same, chunking the samples for this one view.
void MarkObservedInView(const PointCloud& samples_world,
                        const DepthImage& truth_depth,
                        const CameraIntrinsics& K,
                        const Pose& T_world_camera,
                        const ObservationConfig& config,
                        std::vector<std::uint8_t>* observed);

/// Marks the samples for which `seen(point_world)` is true (same contract as above).
void MarkObservedWhere(const PointCloud& samples_world,
                       const std::function<bool(const Eigen::Vector3d&)>& seen,
                       std::vector<std::uint8_t>* observed);

/// Returns the samples whose `observed` entry is non-zero. @pre observed.size() == samples size.
PointCloud SelectObserved(const PointCloud& samples_world,
                          const std::vector<std::uint8_t>& observed);

/// Parameters of ScoreMap().
struct MapScoreConfig {
  double tau_m =
      0.05;  ///< Distance within which a point or sample counts as matched [m]. @pre > 0.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(tau_m));
  }
};

/// The map scores. Values that cannot be computed (no map points, no observed samples) are NaN.
struct MapScore {
  double tau_m = 0.05;             ///< The threshold used [m].
  double precision = 0;            ///< Map points within tau of the static surface / points.
  double recall = 0;               ///< Observed samples within tau of a map point / samples.
  double fscore = 0;               ///< 2 P R / (P + R); 0 when both are 0.
  double accuracy_mean_m = 0;      ///< Mean distance from map points to the surface [m].
  double accuracy_median_m = 0;    ///< Median of the same (numpy median) [m].
  int points = 0;                  ///< Map points scored.
  int ghost_points = 0;            ///< Map points whose nearest surface is a dynamic object.
  int observed_samples = 0;        ///< Surface samples that recall was taken over.
  std::vector<float> distances_m;  ///< Distance of each map point to the surface [m].
};

/// Scores `map_points_world` against the true surface `mesh` (all triangles, so that points on a
/// dynamic object are found nearest to it and counted as errors) and against the observed surface
/// samples. @throws std::exception for an invalid config, a bad mesh or an Embree failure.
MapScore ScoreMap(const SurfaceMesh& mesh,
                  const PointCloud& observed_samples_world,
                  const PointCloud& map_points_world,
                  const MapScoreConfig& config = {});

}  // namespace rgbdlab::eval
