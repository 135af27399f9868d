#pragma once

/// Filter consistency (Bar-Shalom, Li and Kirubarajan 2001, sec. 5.4): the normalised estimation
/// error squared (NEES) against the truth, the normalised innovation squared (NIS) of each update,
/// and the chi-square bounds that their averages stay within when the filter is consistent.

#include <Eigen/Core>

namespace rgbdlab {

/// NEES = e^T P^-1 e of an estimation error `error` (estimate - truth) with the filter's
/// covariance `covariance`; chi-square with dim(e) degrees of freedom when the filter is
/// consistent. @pre `covariance` is square, of e's size, and positive definite (else returns NaN).
double Nees(const Eigen::VectorXd& error, const Eigen::MatrixXd& covariance);

/// NIS = nu^T S^-1 nu of an innovation `innovation` with its covariance S = C P C^T + R;
/// chi-square with dim(nu) degrees of freedom. The same formula as Nees, on the innovation.
double Nis(const Eigen::VectorXd& innovation, const Eigen::MatrixXd& innovation_covariance);

/// The chi-square quantile: the x with P(chi2_dof <= x) = `probability`.
/// @pre 0 < probability < 1 and dof >= 1, else throws std::invalid_argument.
double ChiSquareQuantile(double probability, int dof);

/// Two-sided bounds of an average of chi-square values.
struct ChiSquareBounds {
  double lower = 0.0;
  double upper = 0.0;
};

/// The two-sided `confidence` interval of the average of `samples` independent chi-square values
/// with `dof` degrees of freedom each: the sum is chi-square with dof * samples degrees, so the
/// bounds are its (1 -+ confidence) / 2 quantiles divided by `samples` (Bar-Shalom et al. 2001,
/// eq. 5.4.2-6). A consistent filter's average NEES (over Monte-Carlo runs at one step) or
/// time-averaged NIS stays inside them. @pre dof >= 1, samples >= 1, 0 < confidence < 1.
ChiSquareBounds AverageChiSquareBounds(int dof, int samples, double confidence = 0.95);

}  // namespace rgbdlab
