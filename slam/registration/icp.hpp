#pragma once

#include <limits>
#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "core/types.hpp"

namespace rgbdlab::slam {

/// Stopping rules and gates shared by every ICP in rgbdlab; the semantics are PCL's
/// (pcl::IterativeClosestPoint with pcl::registration::DefaultConvergenceCriteria).
struct IcpConfig {
  /// Pairs farther apart than this are not correspondences [m] (3DLM Table B.4, which writes it
  /// as 0.15 * 0.15 m^2: PCL squares the distance internally). @pre > 0.
  double max_correspondence_m = 0.15;
  int max_iterations = 500;  ///< Iteration cap [1] (3DLM Table B.4). @pre >= 1.
  /// Stop when one iteration's increment has squared translation <= this [m^2] and
  /// cos(rotation angle) >= 1 - this [1] (3DLM Table B.4; PCL's transformation epsilon, which
  /// compares the *squared* translation). @pre >= 0.
  double transformation_epsilon = 1e-5;
  /// Stop when the mean squared correspondence distance changes by less than this fraction from
  /// one iteration to the next [1]. PCL's default, -DBL_MAX, disables the test. @pre finite.
  double euclidean_fitness_epsilon = -std::numeric_limits<double>::max();
  /// Fitness only counts source points whose nearest target is within this distance [m]; 0 means
  /// no limit, as PCL's getFitnessScore() called without argument (3DLM's use). @pre >= 0.
  double fitness_max_distance_m = 0.0;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(max_correspondence_m));
    a->Visit(RGBDLAB_NVP(max_iterations));
    a->Visit(RGBDLAB_NVP(transformation_epsilon));
    a->Visit(RGBDLAB_NVP(euclidean_fitness_epsilon));
    a->Visit(RGBDLAB_NVP(fitness_max_distance_m));
  }
};

/// Why an ICP stopped (PCL's DefaultConvergenceCriteria::ConvergenceState).
enum class IcpTermination {
  kNotRun,                 ///< Empty input: nothing was done.
  kMaxIterations,          ///< Reached max_iterations (PCL counts this as converged).
  kTransformEpsilon,       ///< The last increment was below transformation_epsilon.
  kAbsoluteMse,            ///< The mean squared distance changed by less than 1e-12 m^2.
  kRelativeMse,            ///< ... by less than euclidean_fitness_epsilon (relative).
  kTooFewCorrespondences,  ///< Fewer than 3 correspondences: not converged.
};

/// A name for logs and results tables, e.g. "transform_epsilon".
const char* ToString(IcpTermination termination);

/// Outcome of an ICP. A failed alignment is data, not an exception.
struct IcpResult {
  Pose T_target_source = Pose::Identity();  ///< Maps source points into the target frame.
  bool converged = false;                   ///< PCL's hasConverged().
  int iterations = -1;                      ///< Iterations run; -1 when not run.
  /// PCL's getFitnessScore(): mean squared distance from the aligned source points to their
  /// nearest target points (within fitness_max_distance_m when set) [m^2]; -1 when not computed.
  double fitness = -1.0;
  int num_correspondences = -1;  ///< Correspondences of the last iteration.
  IcpTermination termination = IcpTermination::kNotRun;
};

/// Point-to-point ICP by pcl::IterativeClosestPoint<PointXYZ, PointXYZ> (single precision, SVD
/// estimation, k-d tree correspondences): the reference implementation. The target k-d tree is
/// built inside every call.
/// @param guess initial T_target_source.
/// @throws std::exception if the config is invalid.
IcpResult AlignIcpPcl(const PointCloud& source,
                      const PointCloud& target,
                      const Pose& guess,
                      const IcpConfig& config = {});

}  // namespace rgbdlab::slam
