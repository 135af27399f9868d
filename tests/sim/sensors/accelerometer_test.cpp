#include "sim/sensors/accelerometer.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "core/config_io.hpp"
#include "core/io/dataset.hpp"
#include "core/random.hpp"
#include "sim/rigs.hpp"
#include "sim/scenario.hpp"
#include "sim/simulator.hpp"
#include "slam/fusion/ekf.hpp"

namespace rgbdlab::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kG = 9.80665;
constexpr double kDeg = std::numbers::pi / 180.0;
// one count of the +-2 g range as an angle near level: 1 / 819 rad (0.07 deg)
constexpr double kOneCountRad = 1.0 / 819.0;

AccelerometerConfig Noiseless() {
  AccelerometerConfig c;
  c.noise_sigma_counts = 0.0;
  return c;
}

// a body at (roll, pitch, yaw) carrying a Kinect whose optical frame looks along body x
Pose BodyAt(double roll, double pitch, double yaw) {
  Pose T = Pose::Identity();
  T.linear() = RotationFromRollPitchYaw(Eigen::Vector3d(roll, pitch, yaw));
  T.translation() = Eigen::Vector3d(1.0, 2.0, 0.3);
  return T;
}

TEST(AccelerometerConfig, DefaultsAreValid) {
  EXPECT_EQ(AccelerometerConfig{}.Validate(), std::nullopt);
}

TEST(AccelerometerConfig, RejectsInvalid) {
  auto expect = [](auto mutate, const char* field) {
    AccelerometerConfig c;
    mutate(c);
    const auto error = c.Validate();
    ASSERT_TRUE(error.has_value()) << field;
    EXPECT_NE(error->find(field), std::string::npos) << *error;
    EXPECT_THROW(AccelerometerReading(Pose::Identity(), c, 1), std::invalid_argument);
  };
  expect([](AccelerometerConfig& c) { c.counts_per_g = 0; }, "counts_per_g");
  expect([](AccelerometerConfig& c) { c.range_g = 0; }, "range_g");
  expect([](AccelerometerConfig& c) { c.noise_sigma_counts = -1; }, "noise_sigma_counts");
  expect([](AccelerometerConfig& c) { c.gravity_mps2 = NAN; }, "gravity_mps2");
  expect([](AccelerometerConfig& c) { c.seed_stream = -1; }, "seed_stream");
}

TEST(AccelerometerConfig, YamlRoundTrip) {
  AccelerometerConfig c;
  c.noise_sigma_counts = 2.5;
  c.enabled = false;
  const std::string text = SaveYaml(c);
  AccelerometerConfig loaded;
  ReadConfig(ParseYaml(text, "a.yaml"), "a.yaml", &loaded);
  EXPECT_EQ(SaveYaml(loaded), text);
}

TEST(Accelerometer, LevelKinectReadsOneGUpwardsInItsOpticalFrame) {
  // the optical frame's y points down, so +1 g upwards reads -819 counts on y
  const Pose T_world_camera = BodyAt(0.0, 0.0, 0.4) * OpticalFromBody();
  const Eigen::Vector3d a = AccelerometerReading(T_world_camera, Noiseless(), 1);
  EXPECT_EQ(a.x(), 0.0);
  EXPECT_DOUBLE_EQ(a.y(), -kG);
  EXPECT_EQ(a.z(), 0.0);
}

TEST(Accelerometer, RecoversAKnownTiltWithinItsResolution) {
  // body tilts up to 30 degrees, the Kinect mounted with a 10 degree downward tilt; roll and pitch
  // from the reading, rotated into the body's axes, match the truth within one count
  const Pose T_body_camera =
      Pose(Eigen::AngleAxisd(10.0 * kDeg, Eigen::Vector3d::UnitY())) * OpticalFromBody();
  for (const double roll_deg : {-30.0, -5.0, 0.0, 0.3, 12.0, 30.0}) {
    for (const double pitch_deg : {-30.0, -1.0, 0.0, 2.0, 20.0}) {
      const Pose T_world_body = BodyAt(roll_deg * kDeg, pitch_deg * kDeg, 1.0);
      const Eigen::Vector3d a_camera =
          AccelerometerReading(T_world_body * T_body_camera, Noiseless(), 1);
      const Eigen::Vector2d roll_pitch =
          slam::RollPitchFromAccelerometer(T_body_camera.linear() * a_camera);
      EXPECT_NEAR(roll_pitch[0], roll_deg * kDeg, kOneCountRad / std::cos(pitch_deg * kDeg))
          << roll_deg << " " << pitch_deg;
      EXPECT_NEAR(roll_pitch[1], pitch_deg * kDeg, kOneCountRad) << roll_deg << " " << pitch_deg;
    }
  }
}

TEST(Accelerometer, ReadsWholeCountsAndSaturatesAtTheRange) {
  AccelerometerConfig c = Noiseless();
  c.range_g = 0.5;  // full scale below gravity: the level reading clips at -409 counts
  const Eigen::Vector3d a = AccelerometerReading(OpticalFromBody(), c, 1);
  EXPECT_DOUBLE_EQ(a.y(), -409.0 / 819.0 * kG);
  const Eigen::Vector3d tilted =
      AccelerometerReading(BodyAt(0.2, -0.1, 0.0) * OpticalFromBody(), AccelerometerConfig{}, 77);
  for (int i = 0; i < 3; ++i) {
    const double counts = tilted[i] / kG * 819.0;
    EXPECT_NEAR(counts, std::round(counts), 1e-9);
  }
}

TEST(Accelerometer, NoiseHasTheConfiguredSigmaAndFollowsTheSeed) {
  const AccelerometerConfig c;
  const Pose T = BodyAt(0.05, 0.02, 0.0) * OpticalFromBody();
  const Eigen::Vector3d exact = SpecificForceAtRest(T, kG) / kG * 819.0;
  constexpr int kSamples = 4000;
  double sum2 = 0.0;
  for (int s = 0; s < kSamples; ++s) {
    const Eigen::Vector3d counts = AccelerometerReading(T, c, DeriveSeed(5, 13, s)) / kG * 819.0;
    sum2 += (counts - exact).squaredNorm();
  }
  // rounding adds a uniform error of variance 1/12 count^2
  const double sigma = std::sqrt(sum2 / (3 * kSamples));
  EXPECT_NEAR(sigma, std::sqrt(1.5 * 1.5 + 1.0 / 12.0), 0.04);
  EXPECT_EQ(AccelerometerReading(T, c, 99), AccelerometerReading(T, c, 99));
  EXPECT_NE(AccelerometerReading(T, c, 99), AccelerometerReading(T, c, 100));
}

TEST(Accelerometer, SimulatorWritesItAndTheDatasetReadsItBack) {
  ScenarioConfig scenario = LoadScenario("scenes/scenarios/lab_desk_pair.yaml");
  Simulator simulator(scenario, 1);
  const fs::path dir = fs::temp_directory_path() / "rgbdlab_accelerometer_test" / "pair";
  fs::remove_all(dir);
  fs::create_directories(dir.parent_path());
  io::DatasetWriter writer(dir.string(), simulator.calibration());
  std::vector<Eigen::Vector3d> recorded;
  while (auto frame = simulator.Next()) {
    // one reading per frame, of the true camera pose, with the frame's own seed
    ASSERT_TRUE(frame->sensors.accel_camera_mps2.has_value());
    const std::uint64_t seed = DeriveSeed(scenario.seed, 13, frame->sensors.index);
    EXPECT_EQ(
        *frame->sensors.accel_camera_mps2,
        AccelerometerReading(frame->truth.T_world_camera, scenario.sensor.accelerometer, seed));
    // the body is level: in body axes the reading is about +1 g up
    const Eigen::Vector3d a_body =
        frame->sensors.T_body_camera.linear() * *frame->sensors.accel_camera_mps2;
    EXPECT_NEAR(a_body.z(), kG, 0.1);
    EXPECT_LT(slam::RollPitchFromAccelerometer(a_body).norm(), 0.01);
    recorded.push_back(*writer.Recorded(frame->sensors).accel_camera_mps2);
    writer.Write(*frame);
  }
  writer.Finish();
  ASSERT_EQ(recorded.size(), 2u);
  ASSERT_TRUE(fs::exists(dir / "accelerometer.txt"));
  io::DatasetReader reader(dir.string());
  for (const Eigen::Vector3d& expected : recorded) {
    const auto frame = reader.Next();
    ASSERT_TRUE(frame.has_value());
    ASSERT_TRUE(frame->accel_camera_mps2.has_value());
    EXPECT_EQ(*frame->accel_camera_mps2, expected);
  }
}

TEST(Accelerometer, DisabledLeavesFramesWithoutReadings) {
  ScenarioConfig scenario =
      LoadScenario("scenes/scenarios/lab_desk_pair.yaml", {"sensor.accelerometer.enabled=false"});
  Simulator simulator(scenario, 1);
  const auto frame = simulator.Next();
  ASSERT_TRUE(frame.has_value());
  EXPECT_FALSE(frame->sensors.accel_camera_mps2.has_value());
}

}  // namespace
}  // namespace rgbdlab::sim
