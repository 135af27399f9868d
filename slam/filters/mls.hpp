#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of SmoothMls().
struct MlsConfig {
  /// Neighbourhood radius of the local polynomial fit [m]. @pre > 0.
  /// 3DLM Table B.1 lists 0.6 for "Surface reconstruction, radius search"; on 2 cm voxels that
  /// radius averages over thousands of neighbours and rounds off every corner and box edge, so
  /// the default is 0.06 m (three voxels), and 0.6 stays one config line away.
  double search_radius_m = 0.06;
  int polynomial_order = 2;     ///< Order of the fitted surface [1] (PCL's default). @pre 0..4.
  bool compute_normals = true;  ///< Also fill the normals output of SmoothMls() when asked.
  /// "fast": rgbdlab's implementation (a cell grid for the radius search, TBB, double
  /// precision); "pcl": pcl::MovingLeastSquares itself (single-precision points), the oracle.
  /// Both fit and project as PCL does (SIMPLE projection, Gaussian weights exp(-d^2 / r^2)).
  std::string backend = "fast";

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(search_radius_m));
    a->Visit(RGBDLAB_NVP(polynomial_order));
    a->Visit(RGBDLAB_NVP(compute_normals));
    a->Visit(RGBDLAB_NVP(backend));
  }
};

/// Moving-least-squares smoothing (pcl::MovingLeastSquares, no upsampling): each point is
/// projected onto a polynomial surface fitted to its neighbours within search_radius_m (the point
/// included). As in PCL, points with fewer than 3 neighbours are dropped, and points with too few
/// for the polynomial are projected onto the local plane; the output keeps the input order.
/// Non-finite points are dropped. When `normals` is not null and compute_normals is set, it
/// receives one unit normal per output point. The fast backend runs in parallel and its result
/// does not depend on the thread count.
/// @throws std::exception if the config is invalid.
PointCloud SmoothMls(const PointCloud& cloud,
                     const MlsConfig& config = {},
                     std::vector<Eigen::Vector3d>* normals = nullptr);

}  // namespace rgbdlab::slam
