#pragma once

/// The back end of the rgbd_slam pipelines: a pose graph over the odometry's keyframes, with the
/// odometry's relative poses (and optionally wheel odometry) as edges, loop closures found and
/// verified as each keyframe arrives, and Ceres optimisations on a worker thread whose results
/// join the graph at a fixed later keyframe, so that the output does not depend on timing.

#include <future>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "slam/backend/loop_closure.hpp"
#include "slam/backend/pose_graph.hpp"
#include "slam/mapping/occupancy_map.hpp"
#include "slam/odometry/rgbd_icp.hpp"

namespace rgbdlab::slam {

/// Parameters of GraphBackend.
struct BackendConfig {
  bool enabled = false;       ///< Run the back end (the rgbd_slam pipelines) or not (rgbd_icp).
  LoopClosureConfig loops{};  ///< Candidates and their verification.
  PoseGraphConfig graph{};    ///< The optimiser.
  /// The ICP fits' informations are scaled by this before they enter the graph [1]: the dense
  /// pairs' errors are correlated (the same surface, the same disparity terraces), so tens of
  /// thousands of pairs are worth far fewer independent ones (ours). @pre > 0.
  double information_scale = 0.01;
  /// The odometry edges of a front end whose fit gives no information (icp.association
  /// kdtree): a standard deviation in translation [m] ... (ours: a few millimetres per keyframe
  /// step). @pre > 0.
  double odometry_sigma_m = 0.005;
  double odometry_sigma_deg = 0.2;  ///< ... and in rotation [deg] (ours). @pre > 0.
  /// Add wheel-odometry edges between consecutive keyframes where the frames carry it
  /// (odometry.txt; off by default, the papers' rgbd pipelines are vision only).
  bool wheel_odometry = false;
  /// Their standard deviation in translation per metre driven [1] (ours: a P3-DX on a tiled
  /// floor, 2 %) ...
  double wheel_sigma_per_m = 0.02;
  double wheel_sigma_deg_per_m = 2.0;  ///< ... and in rotation [deg/m] (ours). @pre > 0.
  /// After an optimisation, a loop edge whose chi^2 exceeds this is dropped and the graph
  /// optimised again without it (ours: the 99.99 % quantile of chi^2 with 6 degrees of freedom
  /// is 27.9; the loop's information is the fit's, scaled). @pre > 0.
  double max_loop_chi2 = 100.0;
  /// The optimisation a closure starts joins the graph this many keyframes later (or at the
  /// end), meanwhile the front end goes on [1] (ours). @pre >= 0.
  int apply_after_keyframes = 5;
  /// The occupancy map of RESULT/map.bt, built at the end from the keyframes' map points at their
  /// optimised poses (Pipeline::Finish).
  OccupancyMapConfig occupancy;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(loops));
    a->Visit(RGBDLAB_NVP(graph));
    a->Visit(RGBDLAB_NVP(information_scale));
    a->Visit(RGBDLAB_NVP(odometry_sigma_m));
    a->Visit(RGBDLAB_NVP(odometry_sigma_deg));
    a->Visit(RGBDLAB_NVP(wheel_odometry));
    a->Visit(RGBDLAB_NVP(wheel_sigma_per_m));
    a->Visit(RGBDLAB_NVP(wheel_sigma_deg_per_m));
    a->Visit(RGBDLAB_NVP(max_loop_chi2));
    a->Visit(RGBDLAB_NVP(apply_after_keyframes));
    a->Visit(RGBDLAB_NVP(occupancy));
  }
};

/// A keyframe's pose relative to the keyframe before it as a second estimator apart from the front
/// end measured it (the EKF on the wheels and the accelerometer), with its covariance in
/// PoseGraphEdge's residual coordinates (translation x y z [m], then rotation x y z [rad]).
struct KeyframeMotion {
  Pose T_previous_keyframe = Pose::Identity();
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
};

/// A pose graph over keyframes with loop closure.
class GraphBackend {
 public:
  /// @throws std::exception if the config is invalid.
  explicit GraphBackend(const BackendConfig& config);
  ~GraphBackend();
  GraphBackend(const GraphBackend&) = delete;
  GraphBackend& operator=(const GraphBackend&) = delete;

  /// Adds keyframes.back() (the odometry's newest keyframe; the ones before it were added
  /// earlier) as a node with its odometry edge, and `motion` as a kFusion edge beside it (its
  /// information the inverse of its covariance; none when that is not positive definite),
  /// verifies its loop candidates, and starts an optimisation when it closed a loop.
  /// @pre keyframes.size() == number of keyframes added so far + 1.
  void AddKeyframe(const std::vector<Keyframe>& keyframes,
                   const std::optional<KeyframeMotion>& motion = std::nullopt);

  /// Waits for a running optimisation and runs the last one the graph needs: after a closure
  /// since the last one started, or after kFusion edges since then (a graph of two kinds of
  /// sequential edges is worth solving without a closure).
  void Finish();

  /// The keyframes' camera poses in the map frame, optimised where an optimisation has joined.
  const std::vector<Pose>& poses() const { return poses_; }
  /// Every closure tried, in the order tried; a closure dropped after an optimisation is marked
  /// refused there.
  const std::vector<LoopClosure>& loops() const { return loops_; }
  int optimisations() const { return optimisations_; }  ///< Optimisations that joined [1].
  double optimise_ms() const { return optimise_ms_; }   ///< Their total time [ms].
  const BackendConfig& config() const { return config_; }

 private:
  struct Edge {
    PoseGraphEdge edge;
    int loop = -1;  // index into loops_, or -1
  };
  // what an optimisation of a snapshot of the graph returns
  struct Solution {
    std::vector<Pose> poses;
    std::vector<int> dropped_loops;  // indices into loops_
    double time_ms = 0.0;
  };
  static Solution Optimise(std::vector<Pose> poses,
                           std::vector<Edge> edges,
                           const BackendConfig& config);
  // a kFusion edge from keyframe id - 1 to id, when the motion's covariance is positive definite
  void AddFusionEdge(int id, const KeyframeMotion& motion);
  void StartOptimisation();
  void JoinOptimisation();

  BackendConfig config_;
  std::vector<Pose> poses_;
  std::vector<Edge> edges_;
  std::vector<LoopClosure> loops_;
  std::vector<double> path_m_;  // path length along the odometry up to each keyframe [m]
  std::future<Solution> running_;
  int running_since_ = -1;        // keyframes when it started
  bool pending_ = false;          // a closure arrived since the running optimisation started
  bool unsolved_fusion_ = false;  // a kFusion edge arrived since the last optimisation started
  int optimisations_ = 0;
  double optimise_ms_ = 0.0;
};

}  // namespace rgbdlab::slam
