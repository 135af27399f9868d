#include "slam/pipeline/pipeline.hpp"

#include <chrono>
#include <stdexcept>

namespace rgbdlab::slam {

std::optional<std::string> PipelineConfig::Validate() const {
  if (type != "rgbd_icp" && type != "3dlm") {
    return "PipelineConfig::type must be \"rgbd_icp\" or \"3dlm\", got \"" + type + "\"";
  }
  if (auto e = rgbd_icp.Validate()) return "PipelineConfig::rgbd_icp: " + *e;
  if (auto e = mapper_3dlm.Validate()) return "PipelineConfig::mapper_3dlm: " + *e;
  return std::nullopt;
}

Pipeline::Pipeline(const PipelineConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (config_.type == "3dlm") {
    mapper_3dlm_ = std::make_unique<Mapper3dlm>(config_.mapper_3dlm);
  } else {
    rgbd_icp_ = std::make_unique<RgbdIcpOdometry>(config_.rgbd_icp);
  }
}

Pipeline::~Pipeline() = default;

FrameStats Pipeline::Process(const SensorFrame& frame) {
  const auto start = std::chrono::steady_clock::now();
  FrameStats stats = mapper_3dlm_ ? mapper_3dlm_->Process(frame) : rgbd_icp_->Process(frame);
  stats.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

Estimate Pipeline::Finish() const {
  Estimate estimate;
  estimate.trajectory = mapper_3dlm_ ? mapper_3dlm_->trajectory() : rgbd_icp_->trajectory();
  estimate.map = mapper_3dlm_ ? mapper_3dlm_->map().Export() : rgbd_icp_->map().Export();
  return estimate;
}

}  // namespace rgbdlab::slam
