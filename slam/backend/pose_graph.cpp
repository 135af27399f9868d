#include "slam/backend/pose_graph.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <ceres/solver.h>

namespace rgbdlab::slam {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

// a finite rotation (orthonormal, det +1) and a finite translation
bool IsRigid(const Pose& T) {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  const double orthonormality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return orthonormality <= 1e-6 && R.determinant() > 0.0;
}

Eigen::Quaterniond RotationOf(const Pose& T) {
  return Eigen::Quaterniond(T.linear()).normalized();
}

// the upper factor U = L^T of information = L L^T, so that |U e|^2 = e^T information e
Matrix6d SqrtInformation(const Matrix6d& information) {
  return information.llt().matrixU();
}

// the edge's residual before whitening (PoseGraphEdge): the translation of `to` in `from`'s frame
// minus the measured one [m], then the angle-axis of R_meas^T R_from^T R_to [rad]; quaternions in
// Eigen's (x, y, z, w) order
template <typename T>
void RelativePoseError(const Eigen::Vector3d& p_meas,
                       const Eigen::Quaterniond& q_meas_inverse,
                       const T* p_from_data,
                       const T* q_from_data,
                       const T* p_to_data,
                       const T* q_to_data,
                       T* error) {
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_from(p_from_data);
  const Eigen::Map<const Eigen::Quaternion<T>> q_from(q_from_data);
  const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p_to(p_to_data);
  const Eigen::Map<const Eigen::Quaternion<T>> q_to(q_to_data);
  const Eigen::Quaternion<T> q_from_inverse = q_from.conjugate();

  // translation: the estimated p_from_to against the measured one
  Eigen::Map<Eigen::Matrix<T, 3, 1>> translation_error(error);
  translation_error = q_from_inverse * (p_to - p_from) - p_meas.template cast<T>();

  // rotation: what is left of the estimated R_from_to after undoing the measured one
  const Eigen::Quaternion<T> q_error = q_meas_inverse.template cast<T>() * q_from_inverse * q_to;
  const T q_error_wxyz[4] = {q_error.w(), q_error.x(), q_error.y(), q_error.z()};
  ceres::QuaternionToAngleAxis(q_error_wxyz, error + 3);
}

// one edge's whitened residual for ceres::AutoDiffCostFunction<6, 3, 4, 3, 4>
class RelativePoseCost {
 public:
  explicit RelativePoseCost(const PoseGraphEdge& edge)
      : p_meas_(edge.T_from_to.translation()),
        q_meas_inverse_(RotationOf(edge.T_from_to).conjugate()),
        sqrt_information_(SqrtInformation(edge.information)) {}

  template <typename T>
  bool operator()(
      const T* p_from, const T* q_from, const T* p_to, const T* q_to, T* residual) const {
    Eigen::Matrix<T, 6, 1> error;
    RelativePoseError(p_meas_, q_meas_inverse_, p_from, q_from, p_to, q_to, error.data());
    Eigen::Map<Eigen::Matrix<T, 6, 1>> whitened(residual);
    whitened = sqrt_information_.template cast<T>() * error;
    return true;
  }

 private:
  Eigen::Vector3d p_meas_;
  Eigen::Quaterniond q_meas_inverse_;
  Matrix6d sqrt_information_;
};

// the best sparse Cholesky that this Ceres build has: CHOLMOD when it was built with SuiteSparse
ceres::SparseLinearAlgebraLibraryType SparseLibrary() {
  if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    return ceres::SUITE_SPARSE;
  }
  return ceres::EIGEN_SPARSE;
}

}  // namespace

const char* ToString(EdgeKind kind) {
  switch (kind) {
    case EdgeKind::kOdometry:
      return "odometry";
    case EdgeKind::kLoop:
      return "loop";
    case EdgeKind::kWheelOdometry:
      return "wheel_odometry";
    case EdgeKind::kFusion:
      return "fusion";
  }
  return "unknown";
}

Matrix6d IsotropicInformation(double sigma_translation_m, double sigma_rotation_rad) {
  if (!(sigma_translation_m > 0.0) || !std::isfinite(sigma_translation_m)) {
    throw std::invalid_argument("IsotropicInformation: sigma_translation_m must be > 0 and finite");
  }
  if (!(sigma_rotation_rad > 0.0) || !std::isfinite(sigma_rotation_rad)) {
    throw std::invalid_argument("IsotropicInformation: sigma_rotation_rad must be > 0 and finite");
  }
  Vector6d diagonal;
  diagonal.head<3>().setConstant(1.0 / (sigma_translation_m * sigma_translation_m));
  diagonal.tail<3>().setConstant(1.0 / (sigma_rotation_rad * sigma_rotation_rad));
  return diagonal.asDiagonal();
}

std::optional<std::string> PoseGraphConfig::Validate() const {
  if (max_iterations < 1) return "PoseGraphConfig::max_iterations must be >= 1";
  if (!(function_tolerance >= 0.0) || !std::isfinite(function_tolerance)) {
    return "PoseGraphConfig::function_tolerance must be >= 0 and finite";
  }
  if (!(gradient_tolerance >= 0.0) || !std::isfinite(gradient_tolerance)) {
    return "PoseGraphConfig::gradient_tolerance must be >= 0 and finite";
  }
  if (!(parameter_tolerance >= 0.0) || !std::isfinite(parameter_tolerance)) {
    return "PoseGraphConfig::parameter_tolerance must be >= 0 and finite";
  }
  if (!(loop_loss_scale >= 0.0) || !std::isfinite(loop_loss_scale)) {
    return "PoseGraphConfig::loop_loss_scale must be >= 0 and finite";
  }
  return std::nullopt;
}

int PoseGraph::AddNode(const Pose& T_map_node) {
  if (!IsRigid(T_map_node)) {
    throw std::invalid_argument("PoseGraph::AddNode: the pose is not a finite rigid transform");
  }
  poses_.push_back(T_map_node);
  return num_nodes() - 1;
}

void PoseGraph::AddEdge(const PoseGraphEdge& edge) {
  const std::string where = "PoseGraph::AddEdge (" + std::to_string(edge.from) + " -> " +
                            std::to_string(edge.to) + ", " + ToString(edge.kind) + "): ";
  const auto is_node = [this](int id) {
    return id >= 0 && id < num_nodes();
  };
  if (!is_node(edge.from) || !is_node(edge.to)) {
    throw std::invalid_argument(where + "from and to must name existing nodes (0 to " +
                                std::to_string(num_nodes() - 1) + ")");
  }
  if (edge.from == edge.to) throw std::invalid_argument(where + "from and to must differ");
  if (!IsRigid(edge.T_from_to)) {
    throw std::invalid_argument(where + "T_from_to is not a finite rigid transform");
  }
  const Matrix6d& information = edge.information;
  if (!information.allFinite()) throw std::invalid_argument(where + "information is not finite");
  // the factorisation reads one triangle only: an asymmetric matrix would be taken as another one
  const double asymmetry = (information - information.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-9 * std::max(1.0, information.cwiseAbs().maxCoeff())) {
    throw std::invalid_argument(where + "information is not symmetric");
  }
  if (information.llt().info() != Eigen::Success) {
    throw std::invalid_argument(where + "information is not positive definite");
  }
  edges_.push_back(edge);
}

void PoseGraph::SetPose(int id, const Pose& T_map_node) {
  if (id < 0 || id >= num_nodes()) {
    throw std::out_of_range("PoseGraph::SetPose: no node " + std::to_string(id));
  }
  if (!IsRigid(T_map_node)) {
    throw std::invalid_argument("PoseGraph::SetPose: the pose is not a finite rigid transform");
  }
  poses_[id] = T_map_node;
}

const Pose& PoseGraph::pose(int id) const {
  if (id < 0 || id >= num_nodes()) {
    throw std::out_of_range("PoseGraph::pose: no node " + std::to_string(id));
  }
  return poses_[id];
}

PoseGraphSummary PoseGraph::Optimize(const PoseGraphConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  const auto start = std::chrono::steady_clock::now();
  PoseGraphSummary summary;
  summary.num_edges = static_cast<int>(edges_.size());
  if (edges_.empty()) {
    summary.converged = true;
    summary.iterations = 0;
    summary.initial_cost = summary.final_cost = summary.time_ms = 0.0;
    summary.message = "no edges: nothing to optimise";
    return summary;
  }

  // parameters: a position and an Eigen-order unit quaternion per node
  std::vector<Eigen::Vector3d> positions(poses_.size());
  std::vector<Eigen::Quaterniond> rotations(poses_.size());
  for (size_t i = 0; i < poses_.size(); ++i) {
    positions[i] = poses_[i].translation();
    rotations[i] = RotationOf(poses_[i]);
  }

  // problem: one whitened residual per edge, the Cauchy loss on loop closures
  ceres::Problem::Options problem_options;
  problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  ceres::EigenQuaternionManifold quaternion_manifold;
  std::optional<ceres::CauchyLoss> loop_loss;
  if (config.loop_loss_scale > 0.0) loop_loss.emplace(config.loop_loss_scale);
  std::vector<bool> in_problem(poses_.size(), false);
  for (const PoseGraphEdge& edge : edges_) {
    for (const int id : {edge.from, edge.to}) {
      if (in_problem[id]) continue;
      problem.AddParameterBlock(positions[id].data(), 3);
      problem.AddParameterBlock(rotations[id].coeffs().data(), 4, &quaternion_manifold);
      in_problem[id] = true;
    }
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 6, 3, 4, 3, 4>(
        new RelativePoseCost(edge));
    ceres::LossFunction* loss = edge.kind == EdgeKind::kLoop && loop_loss ? &*loop_loss : nullptr;
    problem.AddResidualBlock(cost,
                             loss,
                             positions[edge.from].data(),
                             rotations[edge.from].coeffs().data(),
                             positions[edge.to].data(),
                             rotations[edge.to].coeffs().data());
  }

  // gauge: node 0 is the map origin
  if (in_problem[0]) {
    problem.SetParameterBlockConstant(positions[0].data());
    problem.SetParameterBlockConstant(rotations[0].coeffs().data());
  }

  // solve: Levenberg-Marquardt, sparse normal Cholesky, one thread for the same bytes every run
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  options.sparse_linear_algebra_library_type = SparseLibrary();
  options.num_threads = 1;
  options.max_num_iterations = config.max_iterations;
  options.function_tolerance = config.function_tolerance;
  options.gradient_tolerance = config.gradient_tolerance;
  options.parameter_tolerance = config.parameter_tolerance;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary ceres_summary;
  ceres::Solve(options, &problem, &ceres_summary);

  // update: every node in the problem but the fixed origin
  if (ceres_summary.IsSolutionUsable()) {
    for (size_t i = 1; i < poses_.size(); ++i) {
      if (!in_problem[i]) continue;
      poses_[i].linear() = rotations[i].normalized().toRotationMatrix();
      poses_[i].translation() = positions[i];
    }
  }

  summary.converged = ceres_summary.termination_type == ceres::CONVERGENCE;
  summary.poses_updated = ceres_summary.IsSolutionUsable();
  summary.iterations = ceres_summary.num_successful_steps + ceres_summary.num_unsuccessful_steps;
  summary.initial_cost = ceres_summary.initial_cost;
  summary.final_cost = ceres_summary.final_cost;
  summary.message = ceres_summary.message;
  summary.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

double EdgeChi2(const PoseGraphEdge& edge, const Pose& T_map_from, const Pose& T_map_to) {
  const Eigen::Vector3d p_from = T_map_from.translation();
  const Eigen::Vector3d p_to = T_map_to.translation();
  const Eigen::Quaterniond q_from = RotationOf(T_map_from);
  const Eigen::Quaterniond q_to = RotationOf(T_map_to);
  Vector6d error;
  RelativePoseError(edge.T_from_to.translation(),
                    RotationOf(edge.T_from_to).conjugate(),
                    p_from.data(),
                    q_from.coeffs().data(),
                    p_to.data(),
                    q_to.coeffs().data(),
                    error.data());
  return error.dot(edge.information * error);
}

}  // namespace rgbdlab::slam
