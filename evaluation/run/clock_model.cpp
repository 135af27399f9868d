#include "evaluation/run/clock_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "core/config_io.hpp"

namespace rgbdlab::eval {
namespace {

// the costs in ClockTerms' order
std::vector<double*> Costs(ClockModel* m) {
  return {&m->frame_ns,
          &m->pixel_ns,
          &m->filter_point_ns,
          &m->neighbour_search_ns,
          &m->projective_pair_ns,
          &m->searched_pair_ns,
          &m->keypoint_ns,
          &m->descriptor_comparison_ns,
          &m->ransac_test_ns,
          &m->map_point_ns,
          &m->loop_candidate_ns};
}

constexpr const char* kCostNames[kClockTerms] = {"frame_ns",
                                                 "pixel_ns",
                                                 "filter_point_ns",
                                                 "neighbour_search_ns",
                                                 "projective_pair_ns",
                                                 "searched_pair_ns",
                                                 "keypoint_ns",
                                                 "descriptor_comparison_ns",
                                                 "ransac_test_ns",
                                                 "map_point_ns",
                                                 "loop_candidate_ns"};

// least squares of b on the columns `active` of A (the others 0)
Eigen::VectorXd SolveOn(const Eigen::MatrixXd& A,
                        const Eigen::VectorXd& b,
                        const std::vector<bool>& active) {
  std::vector<int> cols;
  for (int j = 0; j < static_cast<int>(active.size()); ++j) {
    if (active[static_cast<size_t>(j)]) cols.push_back(j);
  }
  Eigen::MatrixXd sub(A.rows(), static_cast<Eigen::Index>(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = A.col(cols[k]);
  const Eigen::VectorXd s = sub.colPivHouseholderQr().solve(b);
  Eigen::VectorXd full = Eigen::VectorXd::Zero(A.cols());
  for (size_t k = 0; k < cols.size(); ++k) full(cols[k]) = s(static_cast<Eigen::Index>(k));
  return full;
}

// min |A x - b| subject to x >= 0 (Lawson and Hanson 1974, algorithm NNLS)
Eigen::VectorXd NonNegativeLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
  const Eigen::Index n = A.cols();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  std::vector<bool> active(static_cast<size_t>(n), false);
  const double tol = 1e-10 * (A.norm() * b.norm() + 1.0);
  for (int outer = 0; outer < 3 * n; ++outer) {
    // the inactive term that would reduce the residual most
    const Eigen::VectorXd w = A.transpose() * (b - A * x);
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!active[static_cast<size_t>(j)] && w(j) > tol && (best < 0 || w(j) > w(best))) best = j;
    }
    if (best < 0) break;
    active[static_cast<size_t>(best)] = true;
    // least squares on the active terms, stepping back while a cost would turn negative
    for (int inner = 0; inner < 3 * n; ++inner) {
      const Eigen::VectorXd s = SolveOn(A, b, active);
      double alpha = 1.0;
      bool feasible = true;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (active[static_cast<size_t>(j)] && s(j) <= 0.0) {
          feasible = false;
          alpha = std::min(alpha, x(j) / (x(j) - s(j)));
        }
      }
      if (feasible) {
        x = s;
        break;
      }
      x += alpha * (s - x);
      for (Eigen::Index j = 0; j < n; ++j) {
        if (active[static_cast<size_t>(j)] && x(j) <= tol) {
          active[static_cast<size_t>(j)] = false;
          x(j) = 0.0;
        }
      }
    }
  }
  return x;
}

}  // namespace

std::optional<std::string> ClockModel::Validate() const {
  if (name.empty()) return "ClockModel::name must not be empty";
  ClockModel copy = *this;
  const std::vector<double*> costs = Costs(&copy);
  for (int k = 0; k < kClockTerms; ++k) {
    const double c = *costs[static_cast<size_t>(k)];
    if (!(c >= 0.0) || !std::isfinite(c)) {
      return std::string("ClockModel::") + kCostNames[k] + " must be >= 0 and finite";
    }
  }
  if (fit.frames < 0) return "ClockModel::fit.frames must be >= 0";
  return std::nullopt;
}

std::vector<double> ClockTerms(const slam::WorkCounts& w) {
  return {1.0,
          static_cast<double>(w.pixels),
          static_cast<double>(w.filter_points),
          static_cast<double>(w.neighbour_searches),
          static_cast<double>(w.projective_pairs),
          static_cast<double>(w.searched_pairs),
          static_cast<double>(w.keypoints),
          static_cast<double>(w.descriptor_comparisons),
          static_cast<double>(w.ransac_tests),
          static_cast<double>(w.map_points),
          static_cast<double>(w.loop_candidates)};
}

double ModelledFrameMs(const ClockModel& model, const slam::WorkCounts& work) {
  ClockModel copy = model;
  const std::vector<double*> costs = Costs(&copy);
  const std::vector<double> terms = ClockTerms(work);
  double ns = 0.0;
  for (int k = 0; k < kClockTerms; ++k) {
    ns += *costs[static_cast<size_t>(k)] * terms[static_cast<size_t>(k)];
  }
  return ns * 1e-6;
}

ClockModel LoadClockModel(const std::string& path) {
  const auto model = LoadYaml<ClockModel>(path);
  if (const auto error = model.Validate()) throw std::invalid_argument(path + ": " + *error);
  return model;
}

ClockModel FitClockModel(const std::vector<ClockSample>& samples) {
  // the design matrix, each term scaled to unit RMS (terms no sample has stay out)
  const Eigen::Index m = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd A(m, kClockTerms);
  Eigen::VectorXd b(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const std::vector<double> terms = ClockTerms(samples[static_cast<size_t>(i)].work);
    for (int k = 0; k < kClockTerms; ++k) A(i, k) = terms[static_cast<size_t>(k)];
    b(i) = samples[static_cast<size_t>(i)].time_ms * 1e6;
  }
  Eigen::VectorXd scale = Eigen::VectorXd::Zero(kClockTerms);
  int occurring = 0;
  for (int k = 0; k < kClockTerms; ++k) {
    const double rms = m > 0 ? A.col(k).norm() / std::sqrt(static_cast<double>(m)) : 0.0;
    if (rms > 0.0) {
      scale(k) = 1.0 / rms;
      ++occurring;
    }
    A.col(k) *= scale(k);
  }
  if (m < occurring || m == 0) {
    throw std::invalid_argument("FitClockModel: " + std::to_string(m) + " frames for " +
                                std::to_string(occurring) + " unit costs");
  }
  const Eigen::VectorXd x = NonNegativeLeastSquares(A, b).cwiseProduct(scale);

  ClockModel model;
  const std::vector<double*> costs = Costs(&model);
  for (int k = 0; k < kClockTerms; ++k) *costs[static_cast<size_t>(k)] = x(k);

  // the fit's quality, in ms
  double sum = 0.0;
  for (const ClockSample& s : samples) sum += s.time_ms;
  const double mean = sum / static_cast<double>(m);
  double ss_res = 0.0;
  double ss_tot = 0.0;
  double max_res = 0.0;
  for (const ClockSample& s : samples) {
    const double r = s.time_ms - ModelledFrameMs(model, s.work);
    ss_res += r * r;
    ss_tot += (s.time_ms - mean) * (s.time_ms - mean);
    max_res = std::max(max_res, std::abs(r));
  }
  model.fit.frames = static_cast<int>(m);
  model.fit.mean_ms = mean;
  model.fit.rms_residual_ms = std::sqrt(ss_res / static_cast<double>(m));
  model.fit.max_residual_ms = max_res;
  model.fit.r2 = ss_tot > 0.0 ? 1.0 - ss_res / ss_tot : 0.0;
  return model;
}

}  // namespace rgbdlab::eval
