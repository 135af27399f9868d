// pcl::IterativeClosestPoint behind rgbdlab types: the reference ICP.
#include <limits>
#include <stdexcept>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>

#include "slam/registration/icp.hpp"

namespace rgbdlab::slam {

namespace {

using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

PclCloud::Ptr ToPcl(const PointCloud& cloud) {
  auto out = pcl::make_shared<PclCloud>();
  out->reserve(cloud.size());
  for (const Eigen::Vector3d& p : cloud) {
    const Eigen::Vector3f f = p.cast<float>();
    out->push_back(pcl::PointXYZ(f.x(), f.y(), f.z()));
  }
  return out;
}

// exposes the iteration count, which PCL keeps protected
class IcpProbe : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> {
 public:
  int iterations() const { return nr_iterations_; }
  int num_correspondences() const { return static_cast<int>(correspondences_->size()); }
};

IcpTermination FromPcl(pcl::registration::DefaultConvergenceCriteria<float>::ConvergenceState s) {
  using State = pcl::registration::DefaultConvergenceCriteria<float>::ConvergenceState;
  switch (s) {
    case State::CONVERGENCE_CRITERIA_ITERATIONS:
      return IcpTermination::kMaxIterations;
    case State::CONVERGENCE_CRITERIA_TRANSFORM:
      return IcpTermination::kTransformEpsilon;
    case State::CONVERGENCE_CRITERIA_ABS_MSE:
      return IcpTermination::kAbsoluteMse;
    case State::CONVERGENCE_CRITERIA_REL_MSE:
      return IcpTermination::kRelativeMse;
    case State::CONVERGENCE_CRITERIA_NO_CORRESPONDENCES:
      return IcpTermination::kTooFewCorrespondences;
    default:
      return IcpTermination::kNotRun;
  }
}

}  // namespace

IcpResult AlignIcpPcl(const PointCloud& source,
                      const PointCloud& target,
                      const Pose& guess,
                      const IcpConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  IcpResult result;
  result.T_target_source = guess;
  if (source.empty() || target.empty()) return result;

  // PCL prints "Not enough correspondences" and the like to stderr; here they are data
  // (IcpResult::termination), so its console is silenced once
  static const bool quiet = [] {
    pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
    return true;
  }();
  (void)quiet;
  IcpProbe icp;
  icp.setInputSource(ToPcl(source));
  icp.setInputTarget(ToPcl(target));
  icp.setMaxCorrespondenceDistance(config.max_correspondence_m);
  icp.setMaximumIterations(config.max_iterations);
  icp.setTransformationEpsilon(config.transformation_epsilon);
  icp.setEuclideanFitnessEpsilon(config.euclidean_fitness_epsilon);
  PclCloud aligned;
  icp.align(aligned, guess.matrix().cast<float>());

  result.T_target_source.matrix() = icp.getFinalTransformation().cast<double>();
  // re-orthonormalise the single-precision rotation
  const Eigen::Quaterniond q(result.T_target_source.linear());
  result.T_target_source.linear() = q.normalized().toRotationMatrix();
  result.converged = icp.hasConverged();
  result.iterations = icp.iterations();
  result.num_correspondences = icp.num_correspondences();
  result.termination = FromPcl(icp.getConvergeCriteria()->getConvergenceState());
  // getFitnessScore compares squared distances against its argument
  const double d = config.fitness_max_distance_m;
  result.fitness = icp.getFitnessScore(d > 0.0 ? d * d : std::numeric_limits<double>::max());
  return result;
}

}  // namespace rgbdlab::slam
