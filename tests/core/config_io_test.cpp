#include "core/config_io.hpp"

#include <limits>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/types.hpp"

namespace rgbdlab {
namespace {

struct InnerConfig {
  double sigma_m = 0.01;  ///< [m]
  Eigen::Vector3d offset_m{1.0, 2.0, 3.0};
  std::optional<std::string> Validate() const {
    if (!(sigma_m >= 0)) return "InnerConfig::sigma_m must be >= 0";
    return std::nullopt;
  }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(sigma_m));
    a->Visit(RGBDLAB_NVP(offset_m));
  }
};

struct OuterConfig {
  int count = 3;
  bool enabled = true;
  std::string mode = "fast";
  std::vector<double> speeds_mps{0.1, 0.2};
  Pose T_body_camera = Pose::Identity();
  InnerConfig inner;
  std::optional<std::string> Validate() const {
    if (count < 1) return "OuterConfig::count must be >= 1";
    return inner.Validate();
  }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(count));
    a->Visit(RGBDLAB_NVP(enabled));
    a->Visit(RGBDLAB_NVP(mode));
    a->Visit(RGBDLAB_NVP(speeds_mps));
    a->Visit(RGBDLAB_NVP(T_body_camera));
    a->Visit(RGBDLAB_NVP(inner));
  }
};

OuterConfig Parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  YAML::Node root = ParseYaml(text, "inline.yaml");
  for (const auto& o : overrides) ApplyOverride(&root, o);
  OuterConfig config;
  ReadConfig(root, "inline.yaml", &config);
  return config;
}

TEST(ConfigIo, AbsentKeysKeepDefaults) {
  const OuterConfig c = Parse("count: 7\n");
  EXPECT_EQ(c.count, 7);
  EXPECT_EQ(c.mode, "fast");
  EXPECT_DOUBLE_EQ(c.inner.sigma_m, 0.01);
}

TEST(ConfigIo, UnknownKeyIsAnErrorNamingTheDottedKey) {
  try {
    Parse("inner:\n  sigma: 0.2\n");
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("inline.yaml"));
    EXPECT_THAT(e.what(), testing::HasSubstr("'inner.sigma'"));
    EXPECT_THAT(e.what(), testing::HasSubstr("unknown key"));
  }
}

TEST(ConfigIo, NanAndWrongTypesAreErrors) {
  EXPECT_THROW(Parse("inner: {sigma_m: .nan}\n"), std::invalid_argument);
  EXPECT_THROW(Parse("count: 2.5\n"), std::invalid_argument);
  EXPECT_THROW(Parse("enabled: maybe\n"), std::invalid_argument);
  EXPECT_THROW(Parse("inner: {offset_m: [1, 2]}\n"), std::invalid_argument);
  EXPECT_THROW(Parse("speeds_mps: 3\n"), std::invalid_argument);
}

TEST(ConfigIo, ValidateRunsAfterLoading) {
  try {
    Parse("inner: {sigma_m: -1}\n");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("InnerConfig::sigma_m"));
  }
}

TEST(ConfigIo, DottedOverridesUseTheSameValidation) {
  const OuterConfig c = Parse("count: 2\n", {"inner.sigma_m=0.5", "speeds_mps=[1, 2, 3]"});
  EXPECT_DOUBLE_EQ(c.inner.sigma_m, 0.5);
  EXPECT_EQ(c.speeds_mps.size(), 3u);
  EXPECT_EQ(c.count, 2);
  EXPECT_THROW(Parse("", {"inner.sigmaa=1"}), std::invalid_argument);
  EXPECT_THROW(Parse("", {"novalue"}), std::invalid_argument);
}

TEST(ConfigIo, PoseFromRollPitchYawDegrees) {
  const OuterConfig c = Parse("T_body_camera: {xyz: [0.1, 0, 0.5], rpy_deg: [0, 0, 90]}\n");
  const Eigen::Vector3d x_in_body = c.T_body_camera.linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_in_body.y(), 1.0, 1e-12);
  EXPECT_NEAR(c.T_body_camera.translation().z(), 0.5, 1e-15);
}

TEST(ConfigIo, YamlRoundTripIsExact) {
  OuterConfig original;
  original.count = 11;
  original.inner.sigma_m = 0.1 + 0.2;  // not representable in few digits
  original.T_body_camera = Eigen::Translation3d(0.3, -0.2, 1.1) *
                           Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  const std::string text = SaveYaml(original);
  const OuterConfig loaded = Parse(text);
  EXPECT_EQ(loaded.count, 11);
  EXPECT_EQ(loaded.inner.sigma_m, original.inner.sigma_m);
  EXPECT_TRUE(loaded.T_body_camera.isApprox(original.T_body_camera, 1e-15));
  EXPECT_EQ(SaveYaml(loaded), text);
}

TEST(ConfigIo, FloatsAreWrittenInTheirShortestRoundTripForm) {
  OuterConfig config;
  config.inner.sigma_m = 594.21;
  config.inner.offset_m = Eigen::Vector3d(1e-5, 0.02, -3.0);
  config.speeds_mps = {0.1, 0.30000000000000004, std::numeric_limits<double>::lowest()};
  const std::string text = SaveYaml(config);
  EXPECT_THAT(text, ::testing::HasSubstr("sigma_m: 594.21\n"));
  EXPECT_THAT(text, ::testing::HasSubstr("offset_m: [1e-05, 0.02, -3]"));
  // as many digits as the double needs
  EXPECT_THAT(
      text,
      ::testing::HasSubstr("speeds_mps: [0.1, 0.30000000000000004, -1.7976931348623157e+308]"));
  const OuterConfig loaded = Parse(text);
  EXPECT_EQ(loaded.inner.sigma_m, 594.21);
  EXPECT_EQ(loaded.inner.offset_m, config.inner.offset_m);
  EXPECT_EQ(loaded.speeds_mps, config.speeds_mps);
  EXPECT_EQ(SaveYaml(loaded), text);
}

}  // namespace
}  // namespace rgbdlab
