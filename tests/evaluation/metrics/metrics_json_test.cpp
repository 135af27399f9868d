#include "evaluation/metrics/metrics_json.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace rgbdlab::eval {
namespace {

Trajectory Line(int n, TimestampNs offset_ns = 0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    Pose p = Pose::Identity();
    p.translation() = Eigen::Vector3d(0.1 * i, 0.01 * i * i, 0.0);
    t.Append(offset_ns + 100'000'000LL * i, p);
  }
  return t;
}

TEST(MetricsJson, AteHasTheInterfaceFields) {
  const nlohmann::json j = AteToJson(ComputeAte(Line(20), Line(20)));
  for (const char* key :
       {"rmse_m", "mean_m", "median_m", "std_m", "min_m", "max_m", "pairs", "alignment"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["pairs"], 20);
  EXPECT_EQ(j["alignment"], "se3");
  EXPECT_NEAR(j["rmse_m"].get<double>(), 0.0, 1e-9);
}

TEST(MetricsJson, ValuesThatCouldNotBeComputedAreNull) {
  const nlohmann::json ate = AteToJson(ComputeAte(Line(5), Line(5, 60'000'000'000LL)));
  EXPECT_TRUE(ate["rmse_m"].is_null());
  EXPECT_EQ(ate["pairs"], 0);
  const RpeConfig config;
  const nlohmann::json rpe = RpeToJson(ComputeRpe(Line(5), Line(5, 60'000'000'000LL)), config);
  EXPECT_TRUE(rpe["trans_rmse_m"].is_null());
  EXPECT_EQ(rpe["unit"], "s");
  EXPECT_EQ(rpe["delta"], 1.0);
  MapScore empty;
  empty.precision = std::numeric_limits<double>::quiet_NaN();
  const nlohmann::json map = MapScoreToJson(empty);
  EXPECT_TRUE(map["precision"].is_null());
  for (const char* key : {"tau_m",
                          "accuracy_mean_m",
                          "accuracy_median_m",
                          "precision",
                          "recall",
                          "fscore",
                          "points"}) {
    EXPECT_TRUE(map.contains(key)) << key;
  }
}

}  // namespace
}  // namespace rgbdlab::eval
