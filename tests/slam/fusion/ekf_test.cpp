#include "slam/fusion/ekf.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "core/consistency.hpp"
#include "core/random.hpp"
#include "tests/testing/config_testing.hpp"

namespace rgbdlab::slam {
namespace {

using testing::RejectsNaming;
using testing::YamlRoundTrips;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kExactTol = 1e-9;  // noise-free tracking [m, rad, m/s, rad/s]

TEST(EkfConfig, DefaultsAreValid) {
  EXPECT_EQ(EkfConfig{}.Validate(), std::nullopt);
  EXPECT_NO_THROW(Ekf{});
}

TEST(EkfConfig, RejectsInvalid) {
  auto expect = [](auto mutate, const char* field) {
    EkfConfig c;
    mutate(c);
    EXPECT_TRUE(RejectsNaming(c, field));
    EXPECT_THROW(Ekf{c}, std::invalid_argument) << field;
  };
  expect([](EkfConfig& c) { c.position_sigma_m_per_sqrt_s = -1; }, "position_sigma_m_per_sqrt_s");
  expect([](EkfConfig& c) { c.z_sigma_m_per_sqrt_s = -1; }, "z_sigma_m_per_sqrt_s");
  expect([](EkfConfig& c) { c.tilt_sigma_deg_per_sqrt_s = -1; }, "tilt_sigma_deg_per_sqrt_s");
  expect([](EkfConfig& c) { c.yaw_sigma_deg_per_sqrt_s = NAN; }, "yaw_sigma_deg_per_sqrt_s");
  expect([](EkfConfig& c) { c.v_sigma_mps_per_sqrt_s = 0; }, "v_sigma_mps_per_sqrt_s");
  expect([](EkfConfig& c) { c.omega_sigma_dps_per_sqrt_s = 0; }, "omega_sigma_dps_per_sqrt_s");
  expect([](EkfConfig& c) { c.odometry_wheel_noise_m_per_sqrt_m = -1; },
         "odometry_wheel_noise_m_per_sqrt_m");
  expect([](EkfConfig& c) { c.odometry_wheel_separation_m = 0; }, "odometry_wheel_separation_m");
  expect([](EkfConfig& c) { c.odometry_v_floor_sigma_mps = 0; }, "odometry_v_floor_sigma_mps");
  expect([](EkfConfig& c) { c.odometry_omega_floor_sigma_dps = 0; },
         "odometry_omega_floor_sigma_dps");
  expect([](EkfConfig& c) { c.visual_position_sigma_m = 0; }, "visual_position_sigma_m");
  expect([](EkfConfig& c) { c.visual_angle_sigma_deg = 0; }, "visual_angle_sigma_deg");
  expect([](EkfConfig& c) { c.visual_drift_per_m = -1; }, "visual_drift_per_m");
  expect([](EkfConfig& c) { c.visual_drift_deg_per_m = -1; }, "visual_drift_deg_per_m");
  expect([](EkfConfig& c) { c.visual_drift_deg_per_deg = NAN; }, "visual_drift_deg_per_deg");
  expect([](EkfConfig& c) { c.visual_gate_probability = 0; }, "visual_gate_probability");
  expect([](EkfConfig& c) { c.accel_tilt_sigma_deg = 0; }, "accel_tilt_sigma_deg");
  expect([](EkfConfig& c) { c.gravity_mps2 = 0; }, "gravity_mps2");
  expect([](EkfConfig& c) { c.accel_gate_mps2 = 0; }, "accel_gate_mps2");
  expect([](EkfConfig& c) { c.initial_position_sigma_m = 0; }, "initial_position_sigma_m");
  expect([](EkfConfig& c) { c.initial_angle_sigma_deg = 0; }, "initial_angle_sigma_deg");
  expect([](EkfConfig& c) { c.initial_v_sigma_mps = 0; }, "initial_v_sigma_mps");
  expect([](EkfConfig& c) { c.initial_omega_sigma_dps = 0; }, "initial_omega_sigma_dps");
}

TEST(EkfConfig, YamlRoundTrip) {
  EkfConfig c;
  c.visual_position_sigma_m = 0.02;
  c.accel_gate_mps2 = 0.75;
  EXPECT_TRUE(YamlRoundTrips(c));
}

// the specific force a resting body of state x feels, in body axes
Eigen::Vector3d AccelOf(const EkfState& x, double g = 9.80665) {
  return PoseOfState(x).linear().transpose() * Eigen::Vector3d(0.0, 0.0, g);
}

// non-uniform sample times of 20 to 50 ms [ns]
std::vector<TimestampNs> NonUniformStamps(int n, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<TimestampNs> stamps = {1'000'000'000};
  for (int k = 1; k < n; ++k)
    stamps.push_back(stamps.back() + SecondsToNs(rng.Uniform(0.02, 0.05)));
  return stamps;
}

// drives the model itself from x0 and feeds the filter every noise-free measurement
void ExpectTrackedExactly(const EkfState& x0) {
  const std::vector<TimestampNs> stamps = NonUniformStamps(400, 5);
  Ekf predict_only, ekf;
  predict_only.Initialize(stamps[0], x0, InitialCovariance(ekf.config()));
  ekf.Initialize(stamps[0], x0, InitialCovariance(ekf.config()));
  EkfState truth = x0;
  for (size_t k = 1; k < stamps.size(); ++k) {
    const double T_s = NsToSeconds(stamps[k] - stamps[k - 1]);
    const Pose T_before = PoseOfState(truth);
    truth = CoordinatedTurnStep(truth, T_s);
    EkfMeasurements m;
    m.odometry_v_omega = VelocityFromOdometry(T_before, PoseOfState(truth), T_s);
    EXPECT_NEAR((*m.odometry_v_omega - truth.tail<2>()).cwiseAbs().maxCoeff(), 0.0, 1e-12);
    m.T_map_body_visual = PoseOfState(truth);
    m.accel_body_mps2 = AccelOf(truth);
    const EkfStepSummary s = ekf.Step(stamps[k], m);
    predict_only.Step(stamps[k], {});
    ASSERT_TRUE(s.odometry.applied && s.visual.applied && s.accelerometer.applied);
    EXPECT_NEAR(s.T_s, T_s, 1e-12);
    EXPECT_LT(s.visual.nis, 1e-12);
    EXPECT_LT(EkfStateError(ekf.state(), truth).cwiseAbs().maxCoeff(), kExactTol) << "step " << k;
    EXPECT_LT(EkfStateError(predict_only.state(), truth).cwiseAbs().maxCoeff(), kExactTol)
        << "step " << k;
  }
}

TEST(Ekf, TracksAStraightLineDrivenByTheModelExactly) {
  EkfState x0 = EkfState::Zero();
  x0 << 1.0, -2.0, 0.3, 0.0, 0.0, 0.7, 0.3, 0.0;
  ExpectTrackedExactly(x0);
}

TEST(Ekf, TracksACircleDrivenByTheModelExactly) {
  // several laps (the yaw wraps), slightly tilted so that the accelerometer has work to do
  EkfState x0 = EkfState::Zero();
  x0 << 0.0, 0.0, 0.3, 2.0 * kDeg, -1.5 * kDeg, -3.0, 0.4, 0.6;
  ExpectTrackedExactly(x0);
}

TEST(Ekf, MissingMeasurementsAreNotApplied) {
  Ekf ekf;
  EkfState x0 = EkfState::Zero();
  x0[kEkfV] = 0.2;
  ekf.Initialize(0, x0, InitialCovariance(ekf.config()));
  const double trace_before = ekf.covariance().trace();
  const EkfStepSummary s = ekf.Step(SecondsToNs(0.1), {});
  for (const EkfUpdateSummary* u : {&s.odometry, &s.visual, &s.accelerometer}) {
    EXPECT_FALSE(u->applied);
    EXPECT_EQ(u->nis, -1.0);
  }
  EXPECT_GT(ekf.covariance().trace(), trace_before);
  EXPECT_NEAR(ekf.state()[kEkfX], 0.02, 1e-15);
}

TEST(Ekf, AcceleratingReadingIsGatedOut) {
  Ekf ekf;
  ekf.Initialize(0, Pose::Identity());
  EkfMeasurements m;
  m.accel_body_mps2 = Eigen::Vector3d(2.0, 0.0, 9.80665);  // 0.2 g forward: off by 0.2 m/s^2
  EXPECT_TRUE(ekf.Step(SecondsToNs(0.03), m).accelerometer.applied);
  m.accel_body_mps2 = Eigen::Vector3d(4.0, 0.0, 9.80665);  // off by 0.8 m/s^2
  EXPECT_FALSE(ekf.Step(SecondsToNs(0.06), m).accelerometer.applied);
}

TEST(Ekf, VisualPoseUpdateWrapsTheYawInnovation) {
  EkfConfig config;
  config.visual_gate_probability = 1.0;  // 0.02 rad is 44 in NIS here: no gate
  Ekf ekf(config);
  EkfState x0 = EkfState::Zero();
  x0[kEkfYaw] = kPi - 0.01;
  ekf.Initialize(0, x0, InitialCovariance(ekf.config()));
  Pose measured = Pose::Identity();
  measured.linear() = RotationFromRollPitchYaw(Eigen::Vector3d(0.0, 0.0, -kPi + 0.01));
  const EkfUpdateSummary u = ekf.UpdateVisualPose(measured);
  ASSERT_TRUE(u.applied);
  // 0.02 rad apart across the wrap, not 2 pi - 0.02
  EXPECT_LT(u.nis, 1e3);
  EXPECT_GT(std::abs(ekf.state()[kEkfYaw]), kPi - 0.01);
}

TEST(Ekf, VisualPoseNoiseGrowsWithTheDriftOverThePathAndTheTurning) {
  // a 5 cm innovation in x only: NIS = e^2 / (P_xx + sigma^2), with
  // sigma^2 = sigma_0^2 + (drift_per_m path)^2 in position
  const EkfConfig config;
  Pose measured = Pose::Identity();
  measured.translation().x() = 0.05;
  const double P_xx = std::pow(config.initial_position_sigma_m, 2);
  for (const double path_m : {0.0, 1.0, 10.0}) {
    Ekf ekf(config);
    ekf.Initialize(0, EkfState::Zero(), InitialCovariance(config));
    const EkfUpdateSummary u = ekf.UpdateVisualPose(measured, path_m, 90.0);
    const double sigma2 = std::pow(config.visual_position_sigma_m, 2) +
                          std::pow(config.visual_drift_per_m * path_m, 2);
    EXPECT_NEAR(u.nis, 0.05 * 0.05 / (P_xx + sigma2), 1e-9) << path_m;
  }
  // and in the angles with the path and the turning: a yaw innovation of 1 degree
  measured = Pose::Identity();
  measured.linear() = RotationFromRollPitchYaw(Eigen::Vector3d(0.0, 0.0, kDeg));
  const double P_yaw = std::pow(config.initial_angle_sigma_deg * kDeg, 2);
  Ekf ekf(config);
  ekf.Initialize(0, EkfState::Zero(), InitialCovariance(config));
  const EkfUpdateSummary u = ekf.UpdateVisualPose(measured, 2.0, 180.0);
  const double drift_deg =
      config.visual_drift_deg_per_m * 2.0 + config.visual_drift_deg_per_deg * 180.0;
  const double sigma2 =
      (std::pow(config.visual_angle_sigma_deg, 2) + drift_deg * drift_deg) * kDeg * kDeg;
  EXPECT_NEAR(u.nis, kDeg * kDeg / (P_yaw + sigma2), 1e-6);
}

TEST(Ekf, AVisualPoseBeyondTheGateIsLeftOut) {
  // P and R of a few centimetres: a pose 1 m off has a NIS in the hundreds, beyond the 99.9 %
  // quantile of chi-square(6), 22.46
  Ekf ekf;
  ekf.Initialize(0, EkfState::Zero(), InitialCovariance(ekf.config()));
  Pose far = Pose::Identity();
  far.translation().x() = 1.0;
  const EkfUpdateSummary u = ekf.UpdateVisualPose(far);
  EXPECT_FALSE(u.applied);
  EXPECT_TRUE(u.gated);
  EXPECT_EQ(ekf.state(), EkfState::Zero());
  // 3 sigma in x alone is a NIS of about 9: applied
  Pose near = Pose::Identity();
  near.translation().x() =
      3.0 * std::hypot(ekf.config().visual_position_sigma_m, ekf.config().initial_position_sigma_m);
  const EkfUpdateSummary v = ekf.UpdateVisualPose(near);
  EXPECT_TRUE(v.applied);
  EXPECT_FALSE(v.gated);
  EXPECT_NEAR(v.nis, 9.0, 1e-6);
}

TEST(RollPitchYaw, InvertsRotationFromRollPitchYaw) {
  Rng rng(9);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d rpy(rng.Uniform(-3, 3), rng.Uniform(-1.5, 1.5), rng.Uniform(-3, 3));
    EXPECT_LT((RollPitchYaw(RotationFromRollPitchYaw(rpy)) - rpy).norm(), 1e-12);
    // and the accelerometer sees the same roll and pitch
    EkfState x = EkfState::Zero();
    x.segment<3>(kEkfRoll) = rpy;
    EXPECT_LT((RollPitchFromAccelerometer(AccelOf(x)) - rpy.head<2>()).norm(), 1e-12);
  }
}

TEST(VelocityFromOdometry, InvertsTheCoordinatedTurn) {
  for (const auto& [v, omega] : std::vector<std::pair<double, double>>{
           {0.3, 0.0}, {-0.2, 0.0}, {0.4, 0.8}, {-0.3, -0.5}, {0.0, 1.2}, {0.25, 1e-9}}) {
    EkfState x = EkfState::Zero();
    x << 1.0, 2.0, 0.3, 0.0, 0.0, 2.5, v, omega;
    const double T_s = 0.033;
    const Eigen::Vector2d vw =
        VelocityFromOdometry(PoseOfState(x), PoseOfState(CoordinatedTurnStep(x, T_s)), T_s);
    EXPECT_NEAR(vw[0], v, 1e-12);
    EXPECT_NEAR(vw[1], omega, 1e-12);
  }
}

TEST(OdometryNoise, FollowsTheWheelEncoderModel) {
  EkfConfig c;
  const double T_s = 0.5;
  // straight at 0.2 m/s: each wheel rolls 0.1 m, Var(v) = n^2 0.2 / (4 T^2) + floor^2
  const Eigen::Matrix2d R = OdometryNoise(c, Eigen::Vector2d(0.2, 0.0), T_s);
  const double n2 = c.odometry_wheel_noise_m_per_sqrt_m * c.odometry_wheel_noise_m_per_sqrt_m;
  EXPECT_NEAR(
      R(0, 0), n2 * 0.2 / (4 * T_s * T_s) + std::pow(c.odometry_v_floor_sigma_mps, 2), 1e-18);
  EXPECT_NEAR(R(0, 1), 0.0, 1e-18);
  // turning on the spot: each wheel rolls b omega T / 2, Var(omega) = n^2 omega / (b T) + floor^2
  const Eigen::Matrix2d spot = OdometryNoise(c, Eigen::Vector2d(0.0, 1.0), T_s);
  const double b = c.odometry_wheel_separation_m;
  EXPECT_NEAR(spot(0, 1), 0.0, 1e-18);
  EXPECT_NEAR(
      spot(1, 1), n2 / (b * T_s) + std::pow(c.odometry_omega_floor_sigma_dps * kDeg, 2), 1e-15);
  // turning while driving: the right wheel rolls farther, so v and omega errors correlate
  EXPECT_GT(OdometryNoise(c, Eigen::Vector2d(0.2, 0.5), T_s)(0, 1), 0.0);
}

// draws N(0, cov) with a Cholesky factor
template <int N>
Eigen::Matrix<double, N, 1> Draw(const Eigen::Matrix<double, N, N>& cov, Rng* rng) {
  Eigen::Matrix<double, N, 1> z;
  for (int i = 0; i < N; ++i) z[i] = rng->Gaussian();
  return cov.llt().matrixL() * z;
}

TEST(Ekf, NeesOfASimulatedRunAveragesTheStateDimension) {
  // Monte-Carlo (Bar-Shalom sec. 5.4): the truth follows the model with process noise Q, the
  // measurements carry noise R; a consistent filter's NEES averages 8 over the runs
  EkfConfig c;
  c.odometry_wheel_noise_m_per_sqrt_m = 0.0;  // R of the odometry independent of the reading
  c.visual_gate_probability = 1.0;            // every visual pose applied, however improbable
  constexpr int kRuns = 200;
  constexpr int kSteps = 60;
  const double accel_sigma = c.accel_tilt_sigma_deg * kDeg;
  Rng rng(2001);
  std::vector<double> nees_sum(kSteps, 0.0);
  double nis_visual_sum = 0.0;
  int nis_visual_count = 0;
  for (int run = 0; run < kRuns; ++run) {
    EkfState mean = EkfState::Zero();
    mean << 0.0, 0.0, 0.3, 0.0, 0.0, 0.5, 0.3, 0.2;
    const EkfMatrix P0 = InitialCovariance(c);
    const EkfState truth0 = mean + Draw<kEkfStateDim>(P0, &rng);
    Ekf ekf(c);
    ekf.Initialize(0, mean, P0);
    EkfState truth = truth0;
    TimestampNs t_ns = 0;
    for (int k = 0; k < kSteps; ++k) {
      const double T_s = rng.Uniform(0.025, 0.045);
      t_ns += SecondsToNs(T_s);
      const double T_k = NsToSeconds(SecondsToNs(T_s));
      // the wheels measure the speed that drives the interval: the truth's before the step
      const Eigen::Vector2d vw = truth.tail<2>();
      truth = CoordinatedTurnStep(truth, T_k) + Draw<kEkfStateDim>(ProcessNoise(c, T_k), &rng);
      EkfMeasurements m;
      m.odometry_v_omega = vw + Draw<2>(OdometryNoise(c, vw, T_k), &rng);
      Eigen::Matrix<double, 6, 6> R_visual = Eigen::Matrix<double, 6, 6>::Zero();
      R_visual.diagonal() << Eigen::Vector3d::Constant(std::pow(c.visual_position_sigma_m, 2)),
          Eigen::Vector3d::Constant(std::pow(c.visual_angle_sigma_deg * kDeg, 2));
      const Eigen::Matrix<double, 6, 1> pose_noisy = truth.head<6>() + Draw<6>(R_visual, &rng);
      EkfState noisy = truth;
      noisy.head<6>() = pose_noisy;
      m.T_map_body_visual = PoseOfState(noisy);
      EkfState tilted = truth;
      tilted[kEkfRoll] += accel_sigma * rng.Gaussian();
      tilted[kEkfPitch] += accel_sigma * rng.Gaussian();
      m.accel_body_mps2 = AccelOf(tilted);
      const EkfStepSummary s = ekf.Step(t_ns, m);
      ASSERT_TRUE(s.visual.applied);
      nis_visual_sum += s.visual.nis;
      ++nis_visual_count;
      nees_sum[k] += Nees(EkfStateError(ekf.state(), truth), ekf.covariance());
    }
  }
  const ChiSquareBounds bounds = AverageChiSquareBounds(kEkfStateDim, kRuns);
  int inside = 0;
  double mean_of_means = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double average = nees_sum[k] / kRuns;
    inside += average > bounds.lower && average < bounds.upper;
    mean_of_means += average / kSteps;
  }
  RecordProperty("nees_last_step", std::to_string(nees_sum.back() / kRuns));
  RecordProperty("nees_mean_over_steps", std::to_string(mean_of_means));
  RecordProperty("steps_inside_bounds", inside);
  RecordProperty("nis_visual_mean", std::to_string(nis_visual_sum / nis_visual_count));
  // the last step in the 95 % bounds, nearly every step, and the average over steps close to 8
  EXPECT_GT(nees_sum.back() / kRuns, bounds.lower);
  EXPECT_LT(nees_sum.back() / kRuns, bounds.upper);
  EXPECT_GE(inside, kSteps * 85 / 100);
  EXPECT_NEAR(mean_of_means, 8.0, 0.3);
  const ChiSquareBounds nis_bounds = AverageChiSquareBounds(6, nis_visual_count);
  const double nis_mean = nis_visual_sum / nis_visual_count;
  // consecutive NIS of one run are not quite independent: the bound is a guide, 3 % is the check
  EXPECT_NEAR(nis_mean, 6.0, 0.18) << "bounds " << nis_bounds.lower << " " << nis_bounds.upper;
}

TEST(EkfStateError, WrapsTheAngles) {
  EkfState estimate = EkfState::Zero();
  EkfState truth = EkfState::Zero();
  estimate[kEkfYaw] = 3.1;
  truth[kEkfYaw] = -3.1;
  estimate[kEkfX] = 1.0;
  const EkfState error = EkfStateError(estimate, truth);
  EXPECT_NEAR(error[kEkfYaw], 6.2 - 2.0 * std::numbers::pi, 1e-12);
  EXPECT_EQ(error[kEkfX], 1.0);
}

}  // namespace
}  // namespace rgbdlab::slam
