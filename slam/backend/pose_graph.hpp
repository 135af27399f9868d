#pragma once

/// Pose-graph optimisation: keyframe poses in the map frame, relative-pose constraints between
/// them (visual odometry, wheel odometry, loop closures), and a Ceres solve that moves every
/// pose but the first to the constraints' weighted least-squares compromise.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// What kind of constraint an edge is.
enum class EdgeKind {
  kOdometry,       ///< Between consecutive keyframes, from the visual odometry.
  kLoop,           ///< A loop closure: the only kind that gets the robust loss.
  kWheelOdometry,  ///< Between consecutive keyframes, from the wheel encoders.
  kFusion,         ///< Between consecutive keyframes, from the EKF (slam/fusion).
};

/// A name for logs and results tables: "odometry", "loop", "wheel_odometry" or "fusion".
const char* ToString(EdgeKind kind);

/// A relative-pose measurement between two nodes.
///
/// Its residual at the poses T_map_from = (R_from, p_from) and T_map_to = (R_to, p_to) is
///   [ R_from^T (p_to - p_from) - p_meas ;  Log(R_meas^T R_from^T R_to) ]
/// where (R_meas, p_meas) = T_from_to and Log is the rotation's angle-axis vector: translation
/// x y z [m] in `from`'s frame, then rotation x y z [rad]. `information` weighs it in that order.
struct PoseGraphEdge {
  int from = -1;                      ///< Id of the node that the measurement is relative to.
  int to = -1;                        ///< Id of the measured node. @pre != from.
  Pose T_from_to = Pose::Identity();  ///< Measured pose of `to` in `from`'s frame.
  /// Inverse covariance of the residual (translation [1/m^2], rotation [1/rad^2] and their cross
  /// terms). @pre finite, symmetric, positive definite.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Identity();
  EdgeKind kind = EdgeKind::kOdometry;  ///< What measured it.
};

/// The information matrix of independent errors: sigma_translation_m on each translation axis
/// and sigma_rotation_rad about each rotation axis (diag(1/sigma_t^2 x3, 1/sigma_r^2 x3)).
/// @throws std::invalid_argument unless both sigmas are finite and > 0.
Eigen::Matrix<double, 6, 6> IsotropicInformation(double sigma_translation_m,
                                                 double sigma_rotation_rad);

/// Parameters of PoseGraph::Optimize(). The tolerances are Ceres's (ceres::Solver::Options).
struct PoseGraphConfig {
  int max_iterations = 100;  ///< Levenberg-Marquardt iteration cap [1]. @pre >= 1.
  /// Stop when one step lowers the cost by less than this fraction of it [1] (Ceres's default is
  /// 1e-6; ours is tighter, for a few more iterations). @pre >= 0.
  double function_tolerance = 1e-9;
  /// Stop when the projected gradient's max norm is below this [1] (Ceres's default). @pre >= 0.
  double gradient_tolerance = 1e-10;
  /// Stop when a step is shorter than this fraction of the parameters' norm [1] (Ceres's
  /// default). @pre >= 0.
  double parameter_tolerance = 1e-8;
  /// Cauchy loss scale on loop-closure edges, in units of the whitened residual (the square root
  /// of the edge's chi^2) [1]; 0 disables the robust loss. Only kLoop edges get it: an edge whose
  /// chi^2 equals the scale's square keeps half its weight. Ours: 3.55, the square root of the
  /// 95 % quantile of chi^2 with 6 degrees of freedom (12.59), so that a correct closure whose
  /// information matches its noise keeps at least half its weight 19 times in 20. @pre >= 0 and
  /// finite.
  double loop_loss_scale = 3.55;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(max_iterations));
    a->Visit(RGBDLAB_NVP(function_tolerance));
    a->Visit(RGBDLAB_NVP(gradient_tolerance));
    a->Visit(RGBDLAB_NVP(parameter_tolerance));
    a->Visit(RGBDLAB_NVP(loop_loss_scale));
  }
};

/// Outcome of PoseGraph::Optimize(). A solve that did not converge is data, not an exception.
struct PoseGraphSummary {
  bool converged = false;  ///< Ceres stopped on one of the tolerances (ceres::CONVERGENCE).
  /// The poses were replaced by the solution (Ceres's IsSolutionUsable()); false leaves them as
  /// they were.
  bool poses_updated = false;
  int iterations = -1;  ///< Iterations run (successful and unsuccessful steps); -1 when not run.
  /// Ceres's cost 0.5 * sum of rho(chi^2) over the edges at the initial poses [1], with rho the
  /// loss (the identity but on loop edges); -1 when not computed.
  double initial_cost = -1.0;
  double final_cost = -1.0;  ///< The same at the solution [1]; -1 when not computed.
  /// Wall time of Optimize(), building the problem and solving it [ms]; -1 when not run.
  double time_ms = -1.0;
  int num_edges = -1;   ///< Edges in the problem; -1 when not run.
  std::string message;  ///< Ceres's reason for stopping, or why nothing was solved.
};

/// Keyframe poses in the map frame and the relative-pose edges between them. Node 0 is the map
/// origin and stays where it was put.
class PoseGraph {
 public:
  /// Adds a node at its initial pose in the map frame; returns its id (0, 1, 2 ... in order).
  /// @throws std::invalid_argument if the pose is not a finite rigid transform.
  int AddNode(const Pose& T_map_node);

  /// Adds a constraint between two existing nodes.
  /// @throws std::invalid_argument if an id names no node, from == to, T_from_to is not a finite
  ///         rigid transform, or the information is not finite, symmetric and positive definite.
  void AddEdge(const PoseGraphEdge& edge);

  /// Replaces a node's pose (e.g. a new initial guess).
  /// @throws std::out_of_range on a bad id, std::invalid_argument if the pose is not a finite
  ///         rigid transform.
  void SetPose(int id, const Pose& T_map_node);

  /// The pose of node `id` in the map frame. @throws std::out_of_range on a bad id.
  const Pose& pose(int id) const;
  int num_nodes() const { return static_cast<int>(poses_.size()); }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }

  /// Optimises all poses but node 0's (held fixed: the map origin) by Levenberg-Marquardt with a
  /// sparse normal Cholesky solve, single-threaded so that the result is the same bytes every run.
  /// Nodes without edges keep their pose. A part of the graph with no path to node 0 has a free
  /// gauge: it is solved, but only up to a rigid motion.
  /// @throws std::invalid_argument if the config is invalid.
  PoseGraphSummary Optimize(const PoseGraphConfig& config);

 private:
  std::vector<Pose> poses_;  // T_map_node by id
  std::vector<PoseGraphEdge> edges_;
};

/// The chi^2 (squared Mahalanobis norm r^T information r) of an edge's residual at the given
/// poses, for consistency checks; no robust loss.
double EdgeChi2(const PoseGraphEdge& edge, const Pose& T_map_from, const Pose& T_map_to);

}  // namespace rgbdlab::slam
