#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Parameters of BionicDepthFilter(), the "bionic vision depth perception model" of paper 000.
struct BionicFilterConfig {
  double beta_m = 4.096;  ///< Sensor visual range beta in h(d) [m] (paper 000 eq. 4). @pre > 0.
  double a_m = 1.22;      ///< Near pole of the best stadia range [m] (paper 000 eq. 4). @pre >= 0.
  double b_m = 3.81;      ///< Far pole of the best stadia range [m] (paper 000 eq. 4). @pre > a_m.
  int num_bands =
      3;  ///< Number i of equal depth bands in (a, b) [1] (paper 000 eqs. 5-7). @pre >= 1.
  std::uint64_t seed = 0;  ///< Seed of the per-band selection (DESIGN.md determinism rule).

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(beta_m));
    a->Visit(RGBDLAB_NVP(a_m));
    a->Visit(RGBDLAB_NVP(b_m));
    a->Visit(RGBDLAB_NVP(num_bands));
    a->Visit(RGBDLAB_NVP(seed));
  }
};

/// What BionicDepthFilter() did in one depth band.
struct BionicBand {
  double lower_m = 0.0;  ///< Band limits [m]; the band is [lower_m, upper_m) inside (a, b).
  double upper_m = 0.0;
  int points_in = 0;           ///< Points whose depth falls in the band.
  double mean_depth_m = -1.0;  ///< Mean depth of those points [m]; -1 when the band is empty.
  double keep_fraction = 0.0;  ///< h(mean depth), the fraction kept [1].
  int points_kept = 0;         ///< round(keep_fraction * points_in).
};

/// Per-call diagnostics of BionicDepthFilter().
struct BionicFilterSummary {
  int points_in = 0;              ///< All input points.
  int points_outside = 0;         ///< Points with depth outside (a, b), all dropped.
  int points_kept = 0;            ///< Output size.
  std::vector<BionicBand> bands;  ///< One per band, near to far.
};

/// The depth-perception weight of paper 000 eq. (3): h(d) = 1 - (d / beta)^2 for d in (a, b),
/// 0 otherwise. Depth d in [m].
double BionicWeight(double depth_m, const BionicFilterConfig& config = {});

/// The bionic vision depth perception filter of paper 000 (section II.C, eqs. 3-7).
///
/// The open interval (a, b) is split into num_bands equal bands; a band keeps the fraction
/// h(d_mean) of its points, where d_mean is the mean depth of the band's points, chosen uniformly
/// at random (seeded); points with depth outside (a, b) are dropped, because h = 0 there. The
/// output keeps input order.
///
/// Depth d is the z coordinate of the point in the camera frame, not its range |p|: paper 000
/// says "the distance z in specific (x, y, z) coordinates represents the depth of each pixel which
/// is the closest distance to the camera plane", and its poles a, b and beta are the Kinect's
/// z-depth limits (1220-3810 mm recommended range, 4096 mm maximum depth value). The input must
/// therefore be in the camera's optical frame (z forward).
/// @throws std::exception if the config is invalid.
PointCloud BionicDepthFilter(const PointCloud& cloud_camera,
                             const BionicFilterConfig& config = {},
                             BionicFilterSummary* summary = nullptr);

}  // namespace rgbdlab::slam
