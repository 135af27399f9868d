#include "slam/filters/mls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/surface/mls.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/geometry/cell_grid.hpp"
#include "core/vector_clones.hpp"
#include "slam/filters/finite_points.hpp"
#include "slam/filters/voxel_grid.hpp"

namespace rgbdlab::slam {

namespace {

// roots of the characteristic polynomial of a symmetric 3 x 3 matrix, ascending (pcl::computeRoots)
Eigen::Vector3d ComputeRoots(const Eigen::Matrix3d& m) {
  const auto roots2 = [](double b, double c) {
    const double d = std::max(b * b - 4.0 * c, 0.0);
    const double sd = std::sqrt(d);
    return Eigen::Vector3d(0.0, 0.5 * (b - sd), 0.5 * (b + sd));
  };
  const double c0 = m(0, 0) * m(1, 1) * m(2, 2) + 2.0 * m(0, 1) * m(0, 2) * m(1, 2) -
                    m(0, 0) * m(1, 2) * m(1, 2) - m(1, 1) * m(0, 2) * m(0, 2) -
                    m(2, 2) * m(0, 1) * m(0, 1);
  const double c1 = m(0, 0) * m(1, 1) - m(0, 1) * m(0, 1) + m(0, 0) * m(2, 2) - m(0, 2) * m(0, 2) +
                    m(1, 1) * m(2, 2) - m(1, 2) * m(1, 2);
  const double c2 = m(0, 0) + m(1, 1) + m(2, 2);
  if (std::abs(c0) < std::numeric_limits<double>::epsilon()) return roots2(c2, c1);
  const double c2_over_3 = c2 / 3.0;
  const double a_over_3 = std::min((c1 - c2 * c2_over_3) / 3.0, 0.0);
  const double half_b = 0.5 * (c0 + c2_over_3 * (2.0 * c2_over_3 * c2_over_3 - c1));
  const double q = std::min(half_b * half_b + a_over_3 * a_over_3 * a_over_3, 0.0);
  const double rho = std::sqrt(-a_over_3);
  const double theta = std::atan2(std::sqrt(-q), half_b) / 3.0;
  const double cos_theta = std::cos(theta);
  const double sin_theta = std::sin(theta);
  const double sqrt3 = std::sqrt(3.0);
  Eigen::Vector3d roots(c2_over_3 + 2.0 * rho * cos_theta,
                        c2_over_3 - rho * (cos_theta + sqrt3 * sin_theta),
                        c2_over_3 - rho * (cos_theta - sqrt3 * sin_theta));
  if (roots(0) >= roots(1)) std::swap(roots(0), roots(1));
  if (roots(1) >= roots(2)) {
    std::swap(roots(1), roots(2));
    if (roots(0) >= roots(1)) std::swap(roots(0), roots(1));
  }
  if (roots(0) <= 0.0) return roots2(c2, c1);
  return roots;
}

// unit eigenvector of the smallest eigenvalue, with pcl::eigen33's sign (NaN when degenerate)
Eigen::Vector3d SmallestEigenvector(const Eigen::Matrix3d& covariance) {
  double scale = covariance.cwiseAbs().maxCoeff();
  if (scale <= std::numeric_limits<double>::min()) scale = 1.0;
  Eigen::Matrix3d scaled = covariance / scale;
  const Eigen::Vector3d roots = ComputeRoots(scaled);
  scaled.diagonal().array() -= roots(0);
  Eigen::Matrix3d cross;
  cross << scaled.row(0).cross(scaled.row(1)), scaled.row(0).cross(scaled.row(2)),
      scaled.row(1).cross(scaled.row(2));
  Eigen::Index row = 0;
  const double length = cross.rowwise().norm().maxCoeff(&row);
  return cross.row(row).transpose() / length;
}

struct Projection {
  Eigen::Vector3d point;
  Eigen::Vector3d normal;
};

// the frame of the fitted height field: a neighbour's Gaussian weight, its coordinates (u, v)
// on the plane through `mean` and its height f above it
struct PlaneFrame {
  Eigen::Vector3d mean, u_axis, v_axis, n;
  double inverse_r2;
  struct Local {
    double weight, u, v, f;
  };
  RGBDLAB_INLINE_IN_CLONES Local Of(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - mean;
    return {std::exp(-d.squaredNorm() * inverse_r2), d.dot(u_axis), d.dot(v_axis), d.dot(n)};
  }
};

// the polynomial part of FitAndProject() (pcl::MLSResult::computeMLSSurface): a weighted
// least-squares height field over the plane through `mean` with normal n
template <int Order>
RGBDLAB_INLINE_IN_CLONES Projection FitPolynomial(const std::vector<Eigen::Vector3d>& nb,
                                                  double search_radius_m,
                                                  const Eigen::Vector3d& mean,
                                                  const Eigen::Vector3d& n) {
  constexpr int kCoeff = (Order + 1) * (Order + 2) / 2;
  if (static_cast<int>(nb.size()) < kCoeff) return {mean, n};
  const Eigen::Vector3d v_axis = n.unitOrthogonal();
  const Eigen::Vector3d u_axis = n.cross(v_axis);
  const PlaneFrame frame{mean, u_axis, v_axis, n, 1.0 / (search_radius_m * search_radius_m)};
  using Matrix = Eigen::Matrix<double, kCoeff, kCoeff>;
  using Vector = Eigen::Matrix<double, kCoeff, 1>;
  // the normal equations' upper triangle and right-hand side, summed in local arrays and copied
  // into A and b at the end (Eigen's vectors went through memory at every neighbour)
  Matrix A = Matrix::Zero();
  Vector b;
  if constexpr (Order == 2) {
    // the configured order, four lanes at a time: column col of A gains weighted * terms(col)
    // in every lane (the rows below col unused), the products of the scalar code
    using V4 = double __attribute__((vector_size(32)));
    V4 a_lo[kCoeff] = {}, a_hi[kCoeff] = {};  // rows 0-3 and 4-5 of each column
    V4 rhs_lo = {}, rhs_hi = {};
    for (const Eigen::Vector3d& p : nb) {
      const auto [weight, u, v, f] = frame.Of(p);
      const double terms[kCoeff] = {1.0, v, v * v, u, u * v, u * u};
      const V4 w_lo = weight * V4{terms[0], terms[1], terms[2], terms[3]};
      const V4 w_hi = weight * V4{terms[4], terms[5], 0.0, 0.0};
      for (int col = 0; col < kCoeff; ++col) {
        a_lo[col] += w_lo * terms[col];
        a_hi[col] += w_hi * terms[col];
      }
      rhs_lo += f * w_lo;
      rhs_hi += f * w_hi;
    }
    for (int col = 0; col < kCoeff; ++col) {
      for (int row = 0; row <= col; ++row)
        A(row, col) = row < 4 ? a_lo[col][row] : a_hi[col][row - 4];
      b(col) = col < 4 ? rhs_lo[col] : rhs_hi[col - 4];
    }
  } else {
    double a[kCoeff * (kCoeff + 1) / 2] = {};
    double rhs[kCoeff] = {};
    for (const Eigen::Vector3d& p : nb) {
      const auto [weight, u, v, f] = frame.Of(p);
      // terms u^i v^j in PCL's order: i outer, j inner
      double terms[kCoeff];
      int k = 0;
      double u_pow = 1.0;
      for (int i = 0; i <= Order; ++i) {
        double v_pow = 1.0;
        for (int j = 0; j <= Order - i; ++j) {
          terms[k++] = u_pow * v_pow;
          v_pow *= v;
        }
        u_pow *= u;
      }
      double weighted[kCoeff];
      for (int row = 0; row < kCoeff; ++row) weighted[row] = weight * terms[row];
      int at = 0;
      for (int col = 0; col < kCoeff; ++col) {
        for (int row = 0; row <= col; ++row) a[at++] += weighted[row] * terms[col];
      }
      for (int row = 0; row < kCoeff; ++row) rhs[row] += f * weighted[row];
    }
    int at = 0;
    for (int col = 0; col < kCoeff; ++col) {
      for (int row = 0; row <= col; ++row) A(row, col) = a[at++];
      b(col) = rhs[col];
    }
  }
  const Vector c = A.template selfadjointView<Eigen::Upper>().llt().solve(b);
  if (!std::isfinite(c(0))) return {mean, n};
  // height and slopes at (0, 0): c0, and c(Order + 1) along u, c(1) along v
  return {mean + c(0) * n, (n - c(Order + 1) * u_axis - c(1) * v_axis).normalized()};
}

// the MLS fit of pcl::MLSResult::computeMLSSurface and its SIMPLE projection
// (projectQueryPoint), for query q with neighbours nb (q among them); Order is the polynomial's
template <int Order>
RGBDLAB_INLINE_IN_CLONES Projection FitAndProject(const Eigen::Vector3d& q,
                                                  const std::vector<Eigen::Vector3d>& nb,
                                                  double search_radius_m) {
  // the local plane: centroid and smallest principal direction
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : nb) centroid += p;
  centroid /= static_cast<double>(nb.size());
  // the upper triangle of sum d d^T, element by element as Eigen's rankUpdate computes it (the
  // same bits), without its call per neighbour
  double c00 = 0.0, c01 = 0.0, c11 = 0.0, c02 = 0.0, c12 = 0.0, c22 = 0.0;
  for (const Eigen::Vector3d& p : nb) {
    const double dx = p.x() - centroid.x();
    const double dy = p.y() - centroid.y();
    const double dz = p.z() - centroid.z();
    c00 += dx * dx;
    c01 += dy * dx;
    c11 += dy * dy;
    c02 += dz * dx;
    c12 += dz * dy;
    c22 += dz * dz;
  }
  Eigen::Matrix3d covariance;
  covariance << c00, c01, c02, c01, c11, c12, c02, c12, c22;
  const Eigen::Vector3d n = SmallestEigenvector(covariance);
  if (!n.allFinite()) return {q, Eigen::Vector3d::Zero()};  // PCL keeps the point
  const Eigen::Vector3d mean = q - (q.dot(n) - n.dot(centroid)) * n;

  // a polynomial height field over the plane (Darboux frame u, v, n)
  if constexpr (Order <= 1) {
    return {mean, n};
  } else {
    return FitPolynomial<Order>(nb, search_radius_m, mean, n);
  }
}

RGBDLAB_INLINE_IN_CLONES Projection FitAndProject(const Eigen::Vector3d& q,
                                                  const std::vector<Eigen::Vector3d>& nb,
                                                  const MlsConfig& config) {
  switch (config.polynomial_order) {
    case 0:
      return FitAndProject<0>(q, nb, config.search_radius_m);
    case 1:
      return FitAndProject<1>(q, nb, config.search_radius_m);
    case 2:
      return FitAndProject<2>(q, nb, config.search_radius_m);
    case 3:
      return FitAndProject<3>(q, nb, config.search_radius_m);
    default:
      return FitAndProject<4>(q, nb, config.search_radius_m);
  }
}

PointCloud SmoothMlsFast(const PointCloud& finite,
                         const MlsConfig& config,
                         std::vector<Eigen::Vector3d>* normals) {
  // cells of the search radius: a point's neighbours lie in the 3 x 3 x 3 block around its cell
  const geometry::CellGrid grid(finite, config.search_radius_m);
  const double r2 = config.search_radius_m * config.search_radius_m;
  std::vector<Projection> projected(finite.size());
  std::vector<char> kept(finite.size(), 0);
  tbb::parallel_for(
      tbb::blocked_range<size_t>(0, grid.num_cells()),
      [&](const auto& range) RGBDLAB_VECTOR_CLONES {
        std::vector<geometry::CellGrid::Range> block;
        geometry::BlockPoints candidates;
        std::vector<int> inside;
        std::vector<Eigen::Vector3d> nb;
        for (size_t cell = range.begin(); cell != range.end(); ++cell) {
          grid.BlockRanges(grid.CellCoord(cell), 1, &block);
          candidates.Fill(grid, block);
          const auto [begin, end] = grid.CellRange(cell);
          for (int i = begin; i < end; ++i) {
            // neighbours strictly inside the radius, as PCL's (FLANN's) radius search, in block
            // order
            const Eigen::Vector3d& q = grid.point(i);
            const int count = candidates.Inside(q, r2, &inside);
            nb.clear();
            for (int k = 0; k < count; ++k) {
              nb.push_back(candidates[static_cast<size_t>(inside[static_cast<size_t>(k)])]);
            }
            if (nb.size() < 3) continue;  // PCL drops these points
            const auto at = static_cast<size_t>(grid.index(i));
            projected[at] = FitAndProject(q, nb, config);
            kept[at] = 1;
          }
        }
      });

  PointCloud out;
  out.reserve(finite.size());
  const bool want_normals = normals != nullptr && config.compute_normals;
  for (size_t i = 0; i < finite.size(); ++i) {
    if (!kept[i]) continue;
    out.push_back(projected[i].point);
    if (want_normals) normals->push_back(projected[i].normal);
  }
  return out;
}

PointCloud SmoothMlsPcl(const PointCloud& finite,
                        const MlsConfig& config,
                        std::vector<Eigen::Vector3d>* normals) {
  auto input = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  input->reserve(finite.size());
  for (const Eigen::Vector3d& p : finite) {
    const Eigen::Vector3f f = p.cast<float>();
    input->push_back(pcl::PointXYZ(f.x(), f.y(), f.z()));
  }
  pcl::MovingLeastSquares<pcl::PointXYZ, pcl::PointNormal> mls;
  mls.setInputCloud(input);
  mls.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  mls.setSearchRadius(config.search_radius_m);
  mls.setPolynomialOrder(config.polynomial_order);
  mls.setComputeNormals(config.compute_normals);
  pcl::PointCloud<pcl::PointNormal> output;
  mls.process(output);

  PointCloud out;
  out.reserve(output.size());
  for (const pcl::PointNormal& p : output) {
    out.emplace_back(p.x, p.y, p.z);
    if (normals != nullptr && config.compute_normals) {
      normals->emplace_back(p.normal_x, p.normal_y, p.normal_z);
    }
  }
  return out;
}

}  // namespace

std::optional<std::string> MlsConfig::Validate() const {
  if (!(search_radius_m > 0.0) || !std::isfinite(search_radius_m)) {
    return "MlsConfig::search_radius_m must be > 0 and finite";
  }
  if (polynomial_order < 0 || polynomial_order > 4) {
    return "MlsConfig::polynomial_order must be in [0, 4]";
  }
  if (backend != "fast" && backend != "pcl") {
    return "MlsConfig::backend must be \"fast\" or \"pcl\", got \"" + backend + "\"";
  }
  return std::nullopt;
}

PointCloud SmoothMls(const PointCloud& cloud,
                     const MlsConfig& config,
                     std::vector<Eigen::Vector3d>* normals) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (normals != nullptr) normals->clear();
  PointCloud finite_copy;
  const PointCloud& finite = FinitePoints(cloud, &finite_copy);
  if (finite.empty()) return {};
  if (config.backend == "pcl") return SmoothMlsPcl(finite, config, normals);
  return SmoothMlsFast(finite, config, normals);
}

}  // namespace rgbdlab::slam
