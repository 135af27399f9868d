#include "slam/mapping/decision_rule.hpp"

#include <cmath>
#include <stdexcept>

namespace rgbdlab::slam {

std::optional<std::string> DecisionRuleConfig::Validate() const {
  if (!(max_fitness > 0.0) || !std::isfinite(max_fitness)) {
    return "DecisionRuleConfig::max_fitness must be finite and > 0";
  }
  if (max_consecutive_rejections < 0) {
    return "DecisionRuleConfig::max_consecutive_rejections must be >= 0";
  }
  return std::nullopt;
}

DecisionRule::DecisionRule(const DecisionRuleConfig& config) : config_(config) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
}

bool DecisionRule::IsAcceptable(double fitness) const {
  return fitness >= 0.0 && fitness < config_.max_fitness;
}

FrameDecision DecisionRule::Decide(double fitness) {
  // a good alignment is included (3DLM 4.2.5)
  if (IsAcceptable(fitness)) {
    consecutive_rejections_ = 0;
    return FrameDecision::kAccepted;
  }
  // after too many failures the cloud goes in anyway, so the map keeps growing
  if (consecutive_rejections_ >= config_.max_consecutive_rejections) {
    consecutive_rejections_ = 0;
    return FrameDecision::kForced;
  }
  ++consecutive_rejections_;
  return FrameDecision::kRejected;
}

}  // namespace rgbdlab::slam
