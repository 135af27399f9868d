#include "core/consistency.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

namespace rgbdlab {

namespace {

double QuadraticForm(const Eigen::VectorXd& e, const Eigen::MatrixXd& P) {
  if (P.rows() != e.size() || P.cols() != e.size()) {
    throw std::invalid_argument("Nees/Nis: covariance is " + std::to_string(P.rows()) + "x" +
                                std::to_string(P.cols()) + " for a vector of " +
                                std::to_string(e.size()));
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  // e^T P^-1 e = |L^-1 e|^2
  return llt.matrixL().solve(e).squaredNorm();
}

// the regularised lower incomplete gamma function P(a, x) (Numerical Recipes 6.2: the series
// below x = a + 1, Lentz's continued fraction of Q = 1 - P above)
double RegularizedGammaP(double a, double x) {
  if (x <= 0.0) return 0.0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  constexpr double kEps = 1e-16;
  if (x < a + 1.0) {
    double term = 1.0 / a;
    double sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * kEps) break;
    }
    return sum * std::exp(log_prefix);
  }
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a;
  double c = 1.0 / kTiny;
  double d = 1.0 / b;
  double h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < kEps) break;
  }
  return 1.0 - std::exp(log_prefix) * h;
}

}  // namespace

double Nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance) {
  return QuadraticForm(error, covariance);
}

double Nis(const Eigen::VectorXd& innovation, const Eigen::MatrixXd& innovation_covariance) {
  return QuadraticForm(innovation, innovation_covariance);
}

double ChiSquareQuantile(double probability, int dof) {
  if (!(probability > 0.0 && probability < 1.0)) {
    throw std::invalid_argument("ChiSquareQuantile: probability must be in (0, 1)");
  }
  if (dof < 1) throw std::invalid_argument("ChiSquareQuantile: dof must be >= 1");
  // P(chi2_k <= x) = P(k / 2, x / 2), increasing in x: bracket, then bisect to full precision
  const double a = 0.5 * dof;
  double lo = 0.0;
  double hi = dof + 10.0 * std::sqrt(2.0 * dof) + 10.0;
  while (RegularizedGammaP(a, 0.5 * hi) < probability) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-14 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RegularizedGammaP(a, 0.5 * mid) < probability ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

ChiSquareBounds AverageChiSquareBounds(int dof, int samples, double confidence) {
  if (dof < 1) throw std::invalid_argument("AverageChiSquareBounds: dof must be >= 1");
  if (samples < 1) throw std::invalid_argument("AverageChiSquareBounds: samples must be >= 1");
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("AverageChiSquareBounds: confidence must be in (0, 1)");
  }
  const int total_dof = dof * samples;
  const double tail = 0.5 * (1.0 - confidence);
  return {ChiSquareQuantile(tail, total_dof) / samples,
          ChiSquareQuantile(1.0 - tail, total_dof) / samples};
}

}  // namespace rgbdlab
