#include "slam/mapping/icp_stage.hpp"

#include <stdexcept>

namespace rgbdlab::slam {

std::optional<std::string> IcpStageConfig::Validate() const {
  if (backend != "pcl" && backend != "fast") {
    return "IcpStageConfig::backend must be \"pcl\" or \"fast\", got \"" + backend + "\"";
  }
  if (auto e = fast().Validate()) return "IcpStageConfig: " + *e;
  return std::nullopt;
}

IcpResult AlignIcp(const PointCloud& source,
                   const PointCloud& target,
                   const Pose& guess,
                   const IcpStageConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (config.backend == "fast") return AlignIcpFast(source, target, guess, config.fast());
  return AlignIcpPcl(source, target, guess, config.icp);
}

}  // namespace rgbdlab::slam
