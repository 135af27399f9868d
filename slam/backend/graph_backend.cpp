#include "slam/backend/graph_backend.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>

#include "core/check.hpp"
#include "core/lie.hpp"

namespace rgbdlab::slam {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// the information of a fit of T_from_to for a left perturbation (omega, v), scaled, in the pose
// graph's residual (e_t, e_r) = (v - [t]x omega, R^T omega) to first order, so that
// (omega, v) = A (e_t, e_r) with A = [0 R; I [t]x R]; kept positive definite where the fit left
// a direction free (a sigma of 1 m and 1 rad there)
Matrix6d GraphInformation(const Matrix6d& fit, const Pose& T_from_to, double scale) {
  const Eigen::Matrix3d R = T_from_to.linear();
  const Eigen::Vector3d t = T_from_to.translation();
  Matrix6d A = Matrix6d::Zero();
  A.topRightCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = Eigen::Matrix3d::Identity();
  A.bottomRightCorner<3, 3>() = SkewSymmetric(t) * R;
  Matrix6d information = scale * A.transpose() * fit * A + Matrix6d::Identity();
  return 0.5 * (information + information.transpose());
}

}  // namespace

std::optional<std::string> BackendConfig::Validate() const {
  if (auto e = loops.Validate()) return "BackendConfig::loops: " + *e;
  if (auto e = graph.Validate()) return "BackendConfig::graph: " + *e;
  if (!(information_scale > 0.0) || !std::isfinite(information_scale)) {
    return "BackendConfig::information_scale must be > 0";
  }
  if (!(odometry_sigma_m > 0.0)) return "BackendConfig::odometry_sigma_m must be > 0";
  if (!(odometry_sigma_deg > 0.0)) return "BackendConfig::odometry_sigma_deg must be > 0";
  if (!(wheel_sigma_per_m > 0.0)) return "BackendConfig::wheel_sigma_per_m must be > 0";
  if (!(wheel_sigma_deg_per_m > 0.0)) return "BackendConfig::wheel_sigma_deg_per_m must be > 0";
  if (!(max_loop_chi2 > 0.0)) return "BackendConfig::max_loop_chi2 must be > 0";
  if (apply_after_keyframes < 0) return "BackendConfig::apply_after_keyframes must be >= 0";
  if (auto e = occupancy.Validate()) return "BackendConfig::occupancy: " + *e;
  return std::nullopt;
}

GraphBackend::GraphBackend(const BackendConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
}

GraphBackend::~GraphBackend() {
  if (running_.valid()) running_.wait();
}

void GraphBackend::AddKeyframe(const std::vector<Keyframe>& keyframes,
                               const std::optional<KeyframeMotion>& motion) {
  RGBDLAB_CHECK(keyframes.size() == poses_.size() + 1,
                "GraphBackend::AddKeyframe takes each keyframe once, in order");
  const int id = static_cast<int>(poses_.size());
  const Keyframe& keyframe = keyframes.back();

  // the node, chained from the one before by the odometry, and its odometry edges
  if (id == 0) {
    poses_.push_back(keyframe.T_map_camera);
    path_m_.push_back(0.0);
  } else {
    poses_.push_back(poses_.back() * keyframe.T_previous_keyframe);
    path_m_.push_back(path_m_.back() + keyframe.T_previous_keyframe.translation().norm());
    PoseGraphEdge odometry;
    odometry.from = id - 1;
    odometry.to = id;
    odometry.T_from_to = keyframe.T_previous_keyframe;
    odometry.information =
        keyframe.information.isZero()
            ? IsotropicInformation(config_.odometry_sigma_m,
                                   config_.odometry_sigma_deg * std::numbers::pi / 180.0)
            : GraphInformation(
                  keyframe.information, keyframe.T_previous_keyframe, config_.information_scale);
    odometry.kind = EdgeKind::kOdometry;
    edges_.push_back({odometry, -1});
    const Keyframe& previous = keyframes[keyframes.size() - 2];
    if (config_.wheel_odometry && keyframe.T_odom_camera && previous.T_odom_camera) {
      PoseGraphEdge wheel;
      wheel.from = id - 1;
      wheel.to = id;
      wheel.T_from_to = previous.T_odom_camera->inverse() * *keyframe.T_odom_camera;
      // a floor of 5 mm and 0.5 degrees for the stops and turns on the spot
      const double driven_m = wheel.T_from_to.translation().norm();
      wheel.information = IsotropicInformation(
          std::max(0.005, config_.wheel_sigma_per_m * driven_m),
          std::max(0.5, config_.wheel_sigma_deg_per_m * driven_m) * std::numbers::pi / 180.0);
      wheel.kind = EdgeKind::kWheelOdometry;
      edges_.push_back({wheel, -1});
    }
    if (motion) AddFusionEdge(id, *motion);
  }

  // an optimisation that has run its keyframes joins the graph; one that a closure asked for
  // meanwhile starts
  if (running_.valid() && id >= running_since_ + config_.apply_after_keyframes) {
    JoinOptimisation();
    if (pending_) StartOptimisation();
  }

  // loop closures: the candidates near the current estimate and a random few, verified
  bool closed = false;
  for (const int candidate : FindLoopCandidates(id, poses_, config_.loops)) {
    const Pose T_estimate = poses_[static_cast<size_t>(candidate)].inverse() * poses_.back();
    LoopClosure loop = VerifyLoop(keyframes[static_cast<size_t>(candidate)],
                                  keyframe,
                                  candidate,
                                  id,
                                  T_estimate,
                                  path_m_.back() - path_m_[static_cast<size_t>(candidate)],
                                  config_.loops);
    if (loop.accepted) {
      PoseGraphEdge edge;
      edge.from = candidate;
      edge.to = id;
      edge.T_from_to = loop.T_from_to;
      edge.information =
          GraphInformation(loop.information, loop.T_from_to, config_.information_scale);
      edge.kind = EdgeKind::kLoop;
      edges_.push_back({edge, static_cast<int>(loops_.size())});
      closed = true;
    }
    loops_.push_back(std::move(loop));
  }
  if (!closed) return;
  if (running_.valid()) {
    pending_ = true;
  } else {
    StartOptimisation();
  }
}

void GraphBackend::AddFusionEdge(int id, const KeyframeMotion& motion) {
  // the second estimator's edge, weighted by the inverse of its covariance
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(motion.covariance);
  if (llt.info() != Eigen::Success) return;
  PoseGraphEdge fused;
  fused.from = id - 1;
  fused.to = id;
  fused.T_from_to = motion.T_previous_keyframe;
  fused.information = llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  fused.information = 0.5 * (fused.information + fused.information.transpose()).eval();
  fused.kind = EdgeKind::kFusion;
  edges_.push_back({fused, -1});
  unsolved_fusion_ = true;
}

void GraphBackend::Finish() {
  if (running_.valid()) JoinOptimisation();
  if (pending_ || unsolved_fusion_) {
    StartOptimisation();
    JoinOptimisation();
  }
}

void GraphBackend::StartOptimisation() {
  pending_ = false;
  unsolved_fusion_ = false;
  running_since_ = static_cast<int>(poses_.size()) - 1;
  running_ = std::async(std::launch::async, &GraphBackend::Optimise, poses_, edges_, config_);
}

void GraphBackend::JoinOptimisation() {
  const Solution solution = running_.get();
  ++optimisations_;
  optimise_ms_ += solution.time_ms;

  // the snapshot's nodes take the solution; the ones added since are chained from it by their
  // odometry edges (the first edge of each node, in the order added)
  const size_t solved = solution.poses.size();
  for (size_t i = 0; i < solved; ++i) poses_[i] = solution.poses[i];
  for (const Edge& e : edges_) {
    if (e.edge.kind != EdgeKind::kOdometry || static_cast<size_t>(e.edge.to) < solved) continue;
    poses_[static_cast<size_t>(e.edge.to)] =
        poses_[static_cast<size_t>(e.edge.from)] * e.edge.T_from_to;
  }

  // closures the optimisation found inconsistent leave the graph
  for (const int loop : solution.dropped_loops) {
    loops_[static_cast<size_t>(loop)].accepted = false;
    loops_[static_cast<size_t>(loop)].verdict = "inconsistent with the optimised graph";
    std::erase_if(edges_, [&](const Edge& e) { return e.loop == loop; });
  }
}

GraphBackend::Solution GraphBackend::Optimise(std::vector<Pose> poses,
                                              std::vector<Edge> edges,
                                              const BackendConfig& config) {
  Solution solution;
  // optimise; drop the worst loop edge beyond the chi^2 bound and again, until none is
  while (true) {
    PoseGraph graph;
    for (const Pose& T : poses) graph.AddNode(T);
    for (const Edge& e : edges) graph.AddEdge(e.edge);
    const PoseGraphSummary summary = graph.Optimize(config.graph);
    solution.time_ms += std::max(0.0, summary.time_ms);
    for (int i = 0; i < graph.num_nodes(); ++i) poses[static_cast<size_t>(i)] = graph.pose(i);
    double worst_chi2 = config.max_loop_chi2;
    int worst = -1;
    for (size_t k = 0; k < edges.size(); ++k) {
      if (edges[k].loop < 0) continue;
      const double chi2 = EdgeChi2(edges[k].edge,
                                   poses[static_cast<size_t>(edges[k].edge.from)],
                                   poses[static_cast<size_t>(edges[k].edge.to)]);
      if (chi2 > worst_chi2) {
        worst_chi2 = chi2;
        worst = static_cast<int>(k);
      }
    }
    if (worst < 0) break;
    solution.dropped_loops.push_back(edges[static_cast<size_t>(worst)].loop);
    edges.erase(edges.begin() + worst);
  }
  solution.poses = std::move(poses);
  return solution;
}

}  // namespace rgbdlab::slam
