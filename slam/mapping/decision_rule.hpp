#pragma once

/// The inclusion decision of 3DLM (paper 001, section 4.2.5 and Table B.5).

#include <optional>
#include <string>

#include "core/nvp.hpp"
#include "slam/mapping/frame_stats.hpp"

namespace rgbdlab::slam {

/// Parameters of DecisionRule.
struct DecisionRuleConfig {
  /// A registration is acceptable when 0 <= fitness < this [m^2] (3DLM Table B.5). @pre > 0.
  double max_fitness = 0.01;
  /// After this many rejections in a row, the next unacceptable cloud is forced into the map at
  /// its prior pose [1] (3DLM 4.2.5: "if the last 3 clouds have not been accepted"). @pre >= 0.
  int max_consecutive_rejections = 3;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(max_fitness));
    a->Visit(RGBDLAB_NVP(max_consecutive_rejections));
  }
};

/// Accept / reject / force, from the fitness of each registration in turn (3DLM Figure 4.15).
///
/// Decide(fitness) returns kAccepted when the fitness is acceptable; otherwise kForced when the
/// previous max_consecutive_rejections clouds were all rejected, else kRejected. Accepted and
/// forced clouds both enter the map, so both reset the count of rejections. A negative fitness
/// ("not computed", e.g. no correspondences) is never acceptable. A pure state machine: no
/// clouds, no clocks.
class DecisionRule {
 public:
  /// @throws std::exception if the config is invalid.
  explicit DecisionRule(const DecisionRuleConfig& config = {});

  /// Whether a fitness passes the threshold, without changing the state.
  bool IsAcceptable(double fitness) const;
  /// The decision for the next cloud, whose registration gave `fitness` [m^2].
  FrameDecision Decide(double fitness);

  /// Rejections since the last cloud entered the map.
  int consecutive_rejections() const { return consecutive_rejections_; }
  const DecisionRuleConfig& config() const { return config_; }

 private:
  DecisionRuleConfig config_;
  int consecutive_rejections_ = 0;
};

}  // namespace rgbdlab::slam
