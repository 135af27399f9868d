#include "sim/robot/robot_rig.hpp"

#include <cmath>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>

#include "sim/robot/kinematics.hpp"
#include "sim/robot/path_follower.hpp"
#include "tests/sim/robot/corridor_mesh.hpp"

namespace rgbdlab::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSpeedTolFrac = 0.05;  // the goal: achieved speed within 5 %
constexpr double kOdomTolM = 0.01;      // the goal: odometry within 1 cm over 10 m
constexpr double kSampleHz = 30.0;      // the Kinect rate

/// Everything a test looks at, sampled at 30 Hz until the rig finishes.
struct RunLog {
  std::vector<double> t_s;
  std::vector<Pose> truth, odom;
  std::vector<std::optional<Pose>> localizer;
  std::vector<Eigen::Vector2d> speed;
  RobotSummary summary;
  bool finished = false;
};

RunLog Drive(const RobotConfig& config,
             const testing::CorridorMesh& mesh,
             std::uint64_t seed = 7,
             double max_s = 900.0) {
  RobotRig rig(config, mesh.vertices, mesh.triangles, seed);
  RunLog run;
  for (int k = 0; k / kSampleHz < max_s && !rig.finished(); ++k) {
    rig.StepTo(SecondsToNs(k / kSampleHz));
    run.t_s.push_back(NsToSeconds(rig.now_ns()));
    run.truth.push_back(rig.T_world_body());
    run.odom.push_back(rig.T_odom_body());
    run.localizer.push_back(rig.T_map_body_localizer());
    run.speed.push_back(rig.body_speed());
  }
  run.summary = rig.summary();
  run.finished = rig.finished();
  return run;
}

RobotConfig P3dx(double v_mps, double w_dps, std::vector<Waypoint> path) {
  RobotConfig c;
  c.max_linear_mps = v_mps;
  c.max_angular_dps = w_dps;
  c.path = std::move(path);
  return c;
}

RobotConfig NoiseFree(RobotConfig c) {
  c.odometry.wheel_noise_m_per_sqrt_m = 0.0;
  c.p3dx.wheel_friction = 2.0;
  return c;
}

double PlanarError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).head<2>().norm();
}

// the corners of the P3-DX collision box in the world
std::vector<Eigen::Vector3d> Footprint(const P3dxConfig& p, const Pose& T_world_body) {
  std::vector<Eigen::Vector3d> corners;
  for (double sx : {-0.5, 0.5}) {
    for (double sy : {-0.5, 0.5}) {
      corners.push_back(T_world_body *
                        Eigen::Vector3d(p.box_x_m + sx * p.length_m, sy * p.width_m, 0.1));
    }
  }
  return corners;
}

class StraightSpeed : public ::testing::TestWithParam<double> {};

TEST_P(StraightSpeed, MatchesConfiguredMaximumOnSegmentAB) {
  const double v_max = GetParam();
  const auto mesh = testing::MakeCorridor();
  const RunLog run = Drive(P3dx(v_max, 20.0, testing::Corridor3dlmPath()), mesh);
  ASSERT_TRUE(run.summary.path_completed);
  // samples on A-B (first pass, away from the ends where the robot speeds up and slows down)
  int n = 0;
  double sum = 0.0;
  for (size_t i = 0; i < run.t_s.size(); ++i) {
    const double x = run.truth[i].translation().x();
    if (x > 20.0) break;  // reached B
    if (x < 7.5 || x > 19.0) continue;
    EXPECT_NEAR(run.speed[i][0], v_max, kSpeedTolFrac * v_max) << "t = " << run.t_s[i];
    sum += run.speed[i][0];
    ++n;
  }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sum / n, v_max, 0.01 * v_max);
}

INSTANTIATE_TEST_SUITE_P(Table51, StraightSpeed, ::testing::Values(0.1, 0.2));

class SpotTurn : public ::testing::TestWithParam<double> {};

TEST_P(SpotTurn, RotatesAtConfiguredRate) {
  const double w_dps = GetParam();
  const auto mesh = testing::MakeCorridor();
  const RobotConfig c = P3dx(0.1,
                             w_dps,
                             {Waypoint{.x_m = 5.0, .use_yaw = true, .yaw_deg = 0.0},
                              Waypoint{.x_m = 5.0, .use_yaw = true, .yaw_deg = 170.0}});
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  const double t_ramp_s = w_dps / c.max_angular_accel_dps2;
  const double t_end_s = t_ramp_s + 170.0 / w_dps;
  int n = 0;
  for (size_t i = 0; i < run.t_s.size(); ++i) {
    if (run.t_s[i] < t_ramp_s + 0.5 || run.t_s[i] > t_end_s - t_ramp_s - 0.5) continue;
    EXPECT_NEAR(run.speed[i][1] / kDeg, w_dps, kSpeedTolFrac * w_dps) << "t = " << run.t_s[i];
    EXPECT_LT(run.speed[i][0], 0.01);  // on the spot
    ++n;
  }
  EXPECT_GT(n, 30);
  EXPECT_NEAR(ToPose2(run.truth.back()).yaw_rad, 170.0 * kDeg, 3.0 * kDeg);
}

INSTANTIATE_TEST_SUITE_P(Table51, SpotTurn, ::testing::Values(20.0, 40.0));

TEST(RobotRig, OdometryMatchesTruthWithoutNoiseOver10m) {
  const auto mesh = testing::MakeCorridor();
  const RobotConfig c = NoiseFree(P3dx(
      0.2, 20.0, {Waypoint{.x_m = 1.0}, Waypoint{.x_m = 11.0, .use_yaw = true, .yaw_deg = 90}}));
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  EXPECT_GT(run.summary.distance_m, 9.9);
  double worst_m = 0.0;
  for (size_t i = 0; i < run.truth.size(); ++i) {
    worst_m = std::max(worst_m, PlanarError(run.truth[i], run.odom[i]));
  }
  EXPECT_LT(worst_m, kOdomTolM);
  EXPECT_NEAR(ToPose2(run.odom.back()).yaw_rad, ToPose2(run.truth.back()).yaw_rad, 0.2 * kDeg);
}

TEST(RobotRig, WheelRadiusErrorGivesProportionalDistanceError) {
  const auto mesh = testing::MakeCorridor();
  RobotConfig c = NoiseFree(P3dx(0.2, 20.0, {Waypoint{.x_m = 1.0}, Waypoint{.x_m = 11.0}}));
  c.odometry.wheel_radius_error = Eigen::Vector3d(0.01, 0.01, 0.0);
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  const double truth_m = run.truth.back().translation().x() - run.truth.front().translation().x();
  const double odom_m = run.odom.back().translation().x() - run.odom.front().translation().x();
  EXPECT_NEAR(odom_m / truth_m, 1.01, 0.001);
}

TEST(RobotRig, LocalizerErrorStaysBoundedOverTheCorridorRun) {
  const auto mesh = testing::MakeCorridor();
  const RobotConfig c = P3dx(0.2, 20.0, testing::Corridor3dlmPath());
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  const double bound_m = c.localizer.bound_sigma * c.localizer.sigma_xy_m * std::sqrt(2.0);
  double worst_loc_m = 0.0, worst_odom_m = 0.0, last_quarter_sq = 0.0;
  int last_quarter_n = 0;
  for (size_t i = 0; i < run.truth.size(); ++i) {
    ASSERT_TRUE(run.localizer[i].has_value());
    const double e = PlanarError(run.truth[i], *run.localizer[i]);
    worst_loc_m = std::max(worst_loc_m, e);
    worst_odom_m = std::max(worst_odom_m, PlanarError(run.truth[i], run.odom[i]));
    if (i > 3 * run.truth.size() / 4) {
      last_quarter_sq += e * e;
      ++last_quarter_n;
    }
  }
  // a correction is at most bound_m off, plus 1.5 s of odometry drift
  EXPECT_LT(worst_loc_m, bound_m + 0.02);
  EXPECT_LT(std::sqrt(last_quarter_sq / last_quarter_n), 2.0 * c.localizer.sigma_xy_m);
  EXPECT_GT(worst_odom_m, worst_loc_m);  // odometry alone drifts; the localizer does not
}

TEST(RobotRig, StaysInsideTheCorridorOnTheWholePath) {
  const auto mesh = testing::MakeCorridor();
  const RobotConfig c = P3dx(0.2, 40.0, testing::Corridor3dlmPath());
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  EXPECT_EQ(run.summary.wall_contact_ticks, 0);
  for (size_t i = 0; i < run.truth.size(); ++i) {
    for (const Eigen::Vector3d& p : Footprint(c.p3dx, run.truth[i])) {
      ASSERT_LT(std::abs(p.y()), 1.1) << "t = " << run.t_s[i];
      ASSERT_GT(p.x(), 0.0);
      ASSERT_LT(p.x(), 30.0);
    }
  }
}

TEST(RobotRig, P3dxIsStoppedByAWallItIsSentThrough) {
  const auto mesh = testing::MakeCorridor();
  RobotConfig c = P3dx(0.3, 40.0, {Waypoint{.x_m = 5.0}, Waypoint{.x_m = 5.0, .y_m = 3.0}});
  c.follower.timeout_s = 3.0;
  const RunLog run = Drive(c, mesh);
  EXPECT_TRUE(run.summary.timed_out);
  EXPECT_FALSE(run.summary.path_completed);
  EXPECT_GT(run.summary.wall_contact_ticks, 0);
  for (size_t i = 0; i < run.truth.size(); ++i) {
    for (const Eigen::Vector3d& p : Footprint(c.p3dx, run.truth[i])) {
      ASSERT_LT(p.y(), 1.1 + 0.005) << "t = " << run.t_s[i];
    }
  }
}

TEST(RobotRig, OmniIsStoppedByAWallItIsSentThrough) {
  const auto mesh = testing::MakeCorridor();
  RobotConfig c = P3dx(0.3, 40.0, {Waypoint{.x_m = 5.0}, Waypoint{.x_m = 5.0, .y_m = 3.0}});
  c.type = "omni";
  c.follower.timeout_s = 3.0;
  const RunLog run = Drive(c, mesh);
  EXPECT_TRUE(run.summary.timed_out);
  EXPECT_GT(run.summary.wall_contact_ticks, 0);
  for (const Pose& T : run.truth) {
    ASSERT_LT(T.translation().y() + c.omni.body_radius_m, 1.1 + 0.005);
  }
}

TEST(RobotRig, SameConfigAndSeedGiveByteIdenticalTrajectories) {
  const auto mesh = testing::MakeCorridor();
  RobotConfig c = P3dx(0.2, 40.0, testing::Corridor3dlmPath());
  const RunLog a = Drive(c, mesh, 42, 40.0);
  const RunLog b = Drive(c, mesh, 42, 40.0);
  const RunLog other = Drive(c, mesh, 43, 40.0);
  ASSERT_EQ(a.truth.size(), b.truth.size());
  for (size_t i = 0; i < a.truth.size(); ++i) {
    ASSERT_EQ(std::memcmp(a.truth[i].data(), b.truth[i].data(), 16 * sizeof(double)), 0);
    ASSERT_EQ(std::memcmp(a.odom[i].data(), b.odom[i].data(), 16 * sizeof(double)), 0);
    ASSERT_EQ(std::memcmp(a.localizer[i]->data(), b.localizer[i]->data(), 16 * sizeof(double)), 0);
  }
  // the seed drives odometry and localizer noise
  EXPECT_NE(std::memcmp(a.odom.back().data(), other.odom.back().data(), 16 * sizeof(double)), 0);
}

TEST(RobotRig, OmniCirclesARoomAtTheConfiguredSpeed) {
  // a 10.5 m x 6 m room, circled 1 m from the walls with arcs at the corners
  const auto mesh = testing::MakeCorridor(10.5f, 3.0f);
  RobotConfig c;
  c.type = "omni";
  c.max_linear_mps = 0.2;
  c.max_angular_dps = 20.0;
  c.path = {Waypoint{.x_m = 1.0, .y_m = -2.0},
            Waypoint{.x_m = 9.5, .y_m = -2.0, .turn = "arc", .arc_radius_m = 0.6},
            Waypoint{.x_m = 9.5, .y_m = 2.0, .turn = "arc", .arc_radius_m = 0.6},
            Waypoint{.x_m = 1.0, .y_m = 2.0, .turn = "arc", .arc_radius_m = 0.6},
            Waypoint{.x_m = 1.0, .y_m = -2.0}};
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  EXPECT_EQ(run.summary.wall_contact_ticks, 0);
  const SpeedStats stats = ComputeSpeedStats(run.speed, c.max_linear_mps);
  EXPECT_NEAR(stats.linear_mean_mps, 0.2, 0.02);
  EXPECT_GT(stats.linear_above_half_max_pct, 90.0);
  EXPECT_LT(PlanarError(run.truth.back(), run.odom.back()), 0.5);
}

TEST(RobotRig, SteersOnTheLocalizerWhenAskedTo) {
  // the real robot navigates on its own estimate: truth then deviates by the localizer error
  const auto mesh = testing::MakeCorridor();
  RobotConfig c = P3dx(0.2, 40.0, testing::Corridor3dlmPath());
  c.follower.feedback = "estimate";
  const RunLog run = Drive(c, mesh);
  ASSERT_TRUE(run.summary.path_completed);
  EXPECT_EQ(run.summary.wall_contact_ticks, 0);
  EXPECT_LT(PlanarError(run.truth.back(), ToPose(ReferencePath(c.path, LimitsOf(c)).goal())), 0.2);
}

TEST(RobotRig, HasNoLocalizerPoseWhenDisabled) {
  const auto mesh = testing::MakeCorridor();
  RobotConfig c = P3dx(0.2, 40.0, {Waypoint{.x_m = 1.0}, Waypoint{.x_m = 2.0}});
  c.localizer.enabled = false;
  RobotRig rig(c, mesh.vertices, mesh.triangles, 1);
  rig.StepTo(SecondsToNs(2.0));
  EXPECT_FALSE(rig.T_map_body_localizer().has_value());
  EXPECT_EQ(rig.now_ns(), SecondsToNs(2.0));  // 480 whole ticks of 1/240 s
  rig.StepTo(SecondsToNs(1.0));               // the past is ignored
  EXPECT_EQ(rig.now_ns(), SecondsToNs(2.0));
}

TEST(RobotRig, ReportsTheKinectMountWithTilt) {
  RobotConfig c;
  c.kinect_tilt_deg = 6.0;  // one notch of the Kinect's tilt (3DLM sec. 4.2.2)
  const auto mesh = testing::MakeCorridor();
  const RobotRig rig(c, mesh.vertices, mesh.triangles, 1);
  const Eigen::Vector3d z_body = rig.T_body_kinect().linear().col(2);
  EXPECT_NEAR(z_body.x(), std::cos(6.0 * kDeg), 1e-12);
  EXPECT_NEAR(z_body.z(), std::sin(6.0 * kDeg), 1e-12);  // positive tilt looks up
  EXPECT_NEAR(rig.T_body_kinect().translation().z(), 0.30, 1e-12);
}

}  // namespace
}  // namespace rgbdlab::sim
