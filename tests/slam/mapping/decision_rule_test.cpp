// DecisionRule: 3DLM's accept / reject / forced rule (paper 001, 4.2.5) on scripted fitness values.

#include "slam/mapping/decision_rule.hpp"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/config_io.hpp"

namespace rgbdlab::slam {
namespace {

constexpr FrameDecision A = FrameDecision::kAccepted;
constexpr FrameDecision R = FrameDecision::kRejected;
constexpr FrameDecision F = FrameDecision::kForced;

std::vector<FrameDecision> DecideAll(DecisionRule* rule, const std::vector<double>& fitness) {
  std::vector<FrameDecision> out;
  for (const double f : fitness) out.push_back(rule->Decide(f));
  return out;
}

TEST(DecisionRule, AcceptsBelowThresholdRejectsAtOrAbove) {
  DecisionRule rule;
  EXPECT_EQ(rule.Decide(0.00014), A);  // 3DLM Figure 5.7(b)
  EXPECT_EQ(rule.Decide(0.0099), A);
  EXPECT_EQ(rule.Decide(0.01), R);     // "minor than 0.01": strict
  EXPECT_EQ(rule.Decide(0.80944), R);  // 3DLM Figure 5.7(a)
  EXPECT_EQ(rule.consecutive_rejections(), 2);
}

TEST(DecisionRule, ForcesTheCloudAfterThreeRejectionsInARow) {
  DecisionRule rule;
  const std::vector<double> fitness = {0.001, 0.5, 0.02, 0.3, 0.9, 0.2, 0.005, 0.2, 0.2, 0.2, 0.2};
  const std::vector<FrameDecision> expected = {A, R, R, R, F, R, A, R, R, R, F};
  EXPECT_EQ(DecideAll(&rule, fitness), expected);
  EXPECT_EQ(rule.consecutive_rejections(), 0);
}

TEST(DecisionRule, AnAcceptedCloudResetsTheCount) {
  DecisionRule rule;
  const std::vector<FrameDecision> expected = {R, R, A, R, R, R, A, R};
  EXPECT_EQ(DecideAll(&rule, {0.1, 0.1, 0.001, 0.1, 0.1, 0.1, 0.001, 0.1}), expected);
  EXPECT_EQ(rule.consecutive_rejections(), 1);
}

TEST(DecisionRule, NotComputedFitnessIsNeverAcceptable) {
  DecisionRule rule;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<FrameDecision> expected = {R, R, R, F};
  EXPECT_EQ(DecideAll(&rule, {-1.0, nan, -1.0, -1.0}), expected);
  EXPECT_FALSE(rule.IsAcceptable(-1.0));
  EXPECT_TRUE(rule.IsAcceptable(0.0));
}

TEST(DecisionRule, FollowsItsConfig) {
  DecisionRule rule({.max_fitness = 0.05, .max_consecutive_rejections = 1});
  const std::vector<FrameDecision> expected = {A, R, F, R, F, A};
  EXPECT_EQ(DecideAll(&rule, {0.04, 0.06, 0.06, 0.06, 0.06, 0.0}), expected);
  DecisionRule always_forced({.max_fitness = 0.01, .max_consecutive_rejections = 0});
  EXPECT_EQ(DecideAll(&always_forced, {0.5, 0.5, 0.001}), (std::vector<FrameDecision>{F, F, A}));
}

TEST(FrameDecision, HasTheWordsOfFramesCsv) {
  EXPECT_STREQ(ToString(FrameDecision::kAccepted), "accepted");
  EXPECT_STREQ(ToString(FrameDecision::kRejected), "rejected");
  EXPECT_STREQ(ToString(FrameDecision::kForced), "forced");
  EXPECT_STREQ(ToString(FrameDecision::kSkipped), "skipped");
  EXPECT_STREQ(ToString(FrameDecision::kDropped), "dropped");
}

TEST(DecisionRuleConfig, DefaultsAreValid) {
  const DecisionRuleConfig config;
  EXPECT_EQ(config.Validate(), std::nullopt);
  EXPECT_EQ(config.max_fitness, 0.01);  // 3DLM Table B.5
  EXPECT_EQ(config.max_consecutive_rejections, 3);
}

TEST(DecisionRuleConfig, RejectsInvalid) {
  for (const double bad : {0.0, -0.01, std::numeric_limits<double>::infinity(), std::nan("")}) {
    DecisionRuleConfig config;
    config.max_fitness = bad;
    ASSERT_TRUE(config.Validate().has_value()) << bad;
    EXPECT_NE(config.Validate()->find("DecisionRuleConfig::max_fitness"), std::string::npos);
    EXPECT_THROW(DecisionRule{config}, std::invalid_argument);
  }
  DecisionRuleConfig config;
  config.max_consecutive_rejections = -1;
  ASSERT_TRUE(config.Validate().has_value());
  EXPECT_NE(config.Validate()->find("max_consecutive_rejections"), std::string::npos);
}

TEST(DecisionRuleConfig, YamlRoundTrip) {
  DecisionRuleConfig config;
  config.max_fitness = 0.02;
  config.max_consecutive_rejections = 5;
  DecisionRuleConfig back;
  ReadConfig(ParseYaml(SaveYaml(config), "round trip"), "round trip", &back);
  EXPECT_EQ(back.max_fitness, 0.02);
  EXPECT_EQ(back.max_consecutive_rejections, 5);
}

}  // namespace
}  // namespace rgbdlab::slam
