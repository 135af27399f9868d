#include "slam/backend/pose_graph.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/random.hpp"
#include "tests/testing/config_testing.hpp"

namespace rgbdlab::slam {
namespace {

using testing::RejectsNaming;
using testing::YamlRoundTrips;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

constexpr double kDeg = std::numbers::pi / 180.0;

Pose MakePose(const Eigen::Vector3d& t, double yaw_deg, double roll_deg = 0.0) {
  Pose T = Pose::Identity();
  T.translation() = t;
  T.linear() = (Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(roll_deg * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

Pose Translation(const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.translation() = t;
  return T;
}

// T moved by a random right-multiplied error: sigma_t per axis [m], sigma_r per axis [rad]
Pose Perturbed(const Pose& T, Rng* rng, double sigma_t_m, double sigma_r_rad) {
  const Eigen::Vector3d dt(rng->Gaussian(), rng->Gaussian(), rng->Gaussian());
  const Eigen::Vector3d dr(rng->Gaussian(), rng->Gaussian(), rng->Gaussian());
  Pose E = Translation(sigma_t_m * dt);
  E.linear() = Eigen::AngleAxisd(sigma_r_rad * dr.norm(), dr.normalized()).toRotationMatrix();
  return T * E;
}

double TranslationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

double RotationErrorRad(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

// the largest translation error of the graph's poses against truth [m]
double MaxTranslationError(const PoseGraph& graph, const std::vector<Pose>& truth) {
  double worst = 0.0;
  for (int i = 0; i < graph.num_nodes(); ++i) {
    worst = std::max(worst, TranslationError(graph.pose(i), truth[i]));
  }
  return worst;
}

double MaxRotationErrorRad(const PoseGraph& graph, const std::vector<Pose>& truth) {
  double worst = 0.0;
  for (int i = 0; i < graph.num_nodes(); ++i) {
    worst = std::max(worst, RotationErrorRad(graph.pose(i), truth[i]));
  }
  return worst;
}

// information with a full (correlated) translation block and a stiff rotation block
Matrix6d TranslationInformation(const Eigen::Matrix3d& translation_block) {
  Matrix6d information = IsotropicInformation(1.0, 0.01);
  information.topLeftCorner<3, 3>() = translation_block;
  return information;
}

// 4 keyframes at the corners of a 2 m square, turning 90 degrees left at each, the square placed
// away from the map origin and tilted so that a frame mix-up shows
std::vector<Pose> SquareTruth() {
  const Pose T_map_start = MakePose({1.0, -0.5, 0.3}, 30.0, 10.0);
  std::vector<Pose> truth = {T_map_start};
  const Pose T_side = MakePose({2.0, 0.0, 0.0}, 90.0);
  for (int i = 1; i < 4; ++i) truth.push_back(truth.back() * T_side);
  return truth;
}

// the square's nodes chained from noisy odometry (5 cm and 2 degrees per axis, seed 7), with its
// three odometry edges; the chain does not close
PoseGraph NoisySquare(const std::vector<Pose>& truth) {
  const double sigma_t_m = 0.05;
  const double sigma_r_rad = 2.0 * kDeg;
  Rng rng(7);
  PoseGraph graph;
  graph.AddNode(truth[0]);
  for (int i = 0; i + 1 < 4; ++i) {
    const Pose T_meas = Perturbed(truth[i].inverse() * truth[i + 1], &rng, sigma_t_m, sigma_r_rad);
    graph.AddNode(graph.pose(i) * T_meas);
    graph.AddEdge({.from = i,
                   .to = i + 1,
                   .T_from_to = T_meas,
                   .information = IsotropicInformation(sigma_t_m, sigma_r_rad),
                   .kind = EdgeKind::kOdometry});
  }
  return graph;
}

PoseGraphEdge LoopEdge(int from, int to, const Pose& T_from_to, const Matrix6d& information) {
  return {.from = from,
          .to = to,
          .T_from_to = T_from_to,
          .information = information,
          .kind = EdgeKind::kLoop};
}

TEST(PoseGraphConfig, DefaultsAreValid) {
  const PoseGraphConfig c;
  EXPECT_FALSE(c.Validate());
  EXPECT_EQ(c.max_iterations, 100);
  EXPECT_EQ(c.function_tolerance, 1e-9);
  EXPECT_EQ(c.loop_loss_scale, 3.55);
  // the default is the square root of chi^2_6's 95 % quantile, 12.592
  EXPECT_NEAR(c.loop_loss_scale * c.loop_loss_scale, 12.592, 0.02);
}

TEST(PoseGraphConfig, RejectsInvalid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(
      RejectsNaming(PoseGraphConfig{.max_iterations = 0}, "PoseGraphConfig::max_iterations"));
  EXPECT_TRUE(RejectsNaming(PoseGraphConfig{.function_tolerance = -1},
                            "PoseGraphConfig::function_tolerance"));
  EXPECT_TRUE(RejectsNaming(PoseGraphConfig{.function_tolerance = nan},
                            "PoseGraphConfig::function_tolerance"));
  EXPECT_TRUE(RejectsNaming(PoseGraphConfig{.gradient_tolerance = -1},
                            "PoseGraphConfig::gradient_tolerance"));
  EXPECT_TRUE(RejectsNaming(PoseGraphConfig{.parameter_tolerance = inf},
                            "PoseGraphConfig::parameter_tolerance"));
  EXPECT_TRUE(
      RejectsNaming(PoseGraphConfig{.loop_loss_scale = -1}, "PoseGraphConfig::loop_loss_scale"));
  EXPECT_TRUE(
      RejectsNaming(PoseGraphConfig{.loop_loss_scale = inf}, "PoseGraphConfig::loop_loss_scale"));
  PoseGraph graph;
  graph.AddNode(Pose::Identity());
  EXPECT_THROW(graph.Optimize(PoseGraphConfig{.max_iterations = 0}), std::invalid_argument);
}

TEST(PoseGraphConfig, YamlRoundTrip) {
  EXPECT_TRUE(YamlRoundTrips(PoseGraphConfig{}));
  EXPECT_TRUE(YamlRoundTrips(PoseGraphConfig{.max_iterations = 7,
                                             .function_tolerance = 1e-4,
                                             .gradient_tolerance = 1e-5,
                                             .parameter_tolerance = 1e-6,
                                             .loop_loss_scale = 0.0}));
}

TEST(EdgeKind, NamesEveryKind) {
  EXPECT_STREQ(ToString(EdgeKind::kOdometry), "odometry");
  EXPECT_STREQ(ToString(EdgeKind::kLoop), "loop");
  EXPECT_STREQ(ToString(EdgeKind::kWheelOdometry), "wheel_odometry");
  EXPECT_STREQ(ToString(EdgeKind::kFusion), "fusion");
}

TEST(IsotropicInformation, IsTheInverseVariancePerAxis) {
  const Matrix6d information = IsotropicInformation(0.1, 0.02);
  Matrix6d expected = Matrix6d::Zero();
  expected.diagonal() << 100.0, 100.0, 100.0, 2500.0, 2500.0, 2500.0;
  EXPECT_LT((information - expected).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_THROW(IsotropicInformation(0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(IsotropicInformation(0.1, -1.0), std::invalid_argument);
  EXPECT_THROW(IsotropicInformation(std::numeric_limits<double>::quiet_NaN(), 0.1),
               std::invalid_argument);
}

TEST(PoseGraph, NumbersNodesInOrder) {
  PoseGraph graph;
  EXPECT_EQ(graph.AddNode(Pose::Identity()), 0);
  EXPECT_EQ(graph.AddNode(Translation({1, 0, 0})), 1);
  EXPECT_EQ(graph.AddNode(Translation({2, 0, 0})), 2);
  EXPECT_EQ(graph.num_nodes(), 3);
  graph.SetPose(1, Translation({5, 0, 0}));
  EXPECT_EQ(graph.pose(1).translation().x(), 5.0);
}

TEST(PoseGraph, TwoNodesTakeTheMeasuredRelativePose) {
  const Pose T_map_0 = MakePose({0.4, -1.2, 0.8}, 50.0, -20.0);
  const Pose T_0_1 = MakePose({1.5, 0.3, -0.2}, -35.0, 15.0);
  PoseGraph graph;
  graph.AddNode(T_map_0);
  // the initial guess is 30 cm and 25 degrees off
  graph.AddNode(T_map_0 * T_0_1 * MakePose({0.2, -0.1, 0.2}, 20.0, 15.0));
  graph.AddEdge({.from = 0, .to = 1, .T_from_to = T_0_1});

  const PoseGraphSummary summary = graph.Optimize({});
  EXPECT_TRUE(summary.converged) << summary.message;
  EXPECT_TRUE(summary.poses_updated);
  EXPECT_GT(summary.iterations, 0);
  EXPECT_GT(summary.initial_cost, 0.0);
  EXPECT_LT(summary.final_cost, 1e-14);
  EXPECT_EQ(summary.num_edges, 1);

  // node 0 keeps its exact bytes; node 1 sits where the edge says, to within the step that Ceres's
  // parameter tolerance stops at (about 1e-9 here)
  EXPECT_TRUE(graph.pose(0).matrix() == T_map_0.matrix());
  const Pose T_0_1_estimate = graph.pose(0).inverse() * graph.pose(1);
  EXPECT_LT(TranslationError(T_0_1_estimate, T_0_1), 1e-7);
  EXPECT_LT(RotationErrorRad(T_0_1_estimate, T_0_1), 1e-7);
}

TEST(PoseGraph, LoopClosureCorrectsTheDriftOfANoisySquare) {
  const std::vector<Pose> truth = SquareTruth();
  PoseGraph graph = NoisySquare(truth);
  // the loop edge: last to first, the true relative pose, 1 mm and 0.05 degrees
  graph.AddEdge(
      LoopEdge(3, 0, truth[3].inverse() * truth[0], IsotropicInformation(1e-3, 0.05 * kDeg)));
  const double before_m = MaxTranslationError(graph, truth);
  const double before_rad = MaxRotationErrorRad(graph, truth);
  ASSERT_GT(before_m, 0.15) << "the odometry should drift for the test to mean anything";

  const PoseGraphSummary summary = graph.Optimize({});
  EXPECT_TRUE(summary.converged) << summary.message;
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  // the drift spreads over the 3 odometry edges, so no pose is off by much more than one edge's
  // noise (over seeds 1 to 300, 95 % of the squares end within 15 cm and 4.4 degrees; this one
  // within 6 cm and 2.8 degrees, from 36 cm and 7 degrees)
  const double after_m = MaxTranslationError(graph, truth);
  const double after_rad = MaxRotationErrorRad(graph, truth);
  EXPECT_LT(after_m, 0.10);
  EXPECT_LT(after_rad, 4.0 * kDeg);
  EXPECT_LT(after_m, 0.5 * before_m);
  EXPECT_LT(after_rad, before_rad);
  // the loop adds 6 degrees of freedom of redundancy: twice the final cost is a chi^2_6 draw,
  // below its 99.9 % quantile (22.46) when the weights match the noise
  EXPECT_LT(2.0 * summary.final_cost, 22.46);
  // the stiff loop edge is met; node 0 did not move
  const PoseGraphEdge& loop = graph.edges().back();
  EXPECT_LT(EdgeChi2(loop, graph.pose(3), graph.pose(0)), 1.0);
  EXPECT_TRUE(graph.pose(0).matrix() == truth[0].matrix());
}

TEST(PoseGraph, RobustLossRejectsAWrongLoopClosure) {
  const std::vector<Pose> truth = SquareTruth();
  // two closures with the same information: 3 -> 0 is right, 2 -> 0 is 1.5 m off
  const Matrix6d loop_information = IsotropicInformation(0.02, 1.0 * kDeg);
  const auto make_graph = [&] {
    PoseGraph graph = NoisySquare(truth);
    graph.AddEdge(LoopEdge(3, 0, truth[3].inverse() * truth[0], loop_information));
    graph.AddEdge(LoopEdge(
        2, 0, truth[2].inverse() * truth[0] * Translation({1.5, 0.0, 0.0}), loop_information));
    return graph;
  };

  // the reference: the same square with the right closure only
  PoseGraph reference = NoisySquare(truth);
  reference.AddEdge(LoopEdge(3, 0, truth[3].inverse() * truth[0], loop_information));
  ASSERT_TRUE(reference.Optimize({}).converged);
  std::vector<Pose> reference_poses;
  for (int i = 0; i < 4; ++i) reference_poses.push_back(reference.pose(i));

  // the wrong closure's whitened residual is about 75, where the Cauchy loss leaves it 0.2 % of
  // its weight: what pull is left moves the graph about 2 cm from the reference (the plain loss
  // below moves it 1 m), and it stays near the truth
  PoseGraph robust = make_graph();
  EXPECT_TRUE(robust.Optimize({}).converged);
  EXPECT_LT(MaxTranslationError(robust, reference_poses), 0.03);
  EXPECT_LT(MaxRotationErrorRad(robust, reference_poses), 1.0 * kDeg);
  EXPECT_LT(MaxTranslationError(robust, truth), 0.10);
  EXPECT_LT(MaxRotationErrorRad(robust, truth), 4.0 * kDeg);

  // without the robust loss the same graph is pulled about 1 m from the truth
  PoseGraph plain = make_graph();
  EXPECT_TRUE(plain.Optimize({.loop_loss_scale = 0.0}).converged);
  EXPECT_GT(MaxTranslationError(plain, truth), 0.5);
}

TEST(PoseGraph, OdometryAndWheelOdometryGiveTheInformationWeightedMean) {
  // two translation-only measurements 45 cm apart with correlated translation informations; the
  // rotation residual does not depend on the translation here (node 0 is fixed at the identity),
  // so the optimum is p = (I_a + I_b)^-1 (I_a a + I_b b)
  const Eigen::Vector3d a(1.0, 0.2, -0.1);
  const Eigen::Vector3d b(1.4, -0.1, 0.0);
  Eigen::Matrix3d information_a;
  information_a << 400.0, 50.0, 0.0, 50.0, 300.0, -20.0, 0.0, -20.0, 200.0;  // about 5-7 cm
  Eigen::Matrix3d information_b;
  information_b << 100.0, 0.0, 10.0, 0.0, 150.0, 0.0, 10.0, 0.0, 80.0;  // about 8-11 cm
  const Eigen::Vector3d expected =
      (information_a + information_b).ldlt().solve(information_a * a + information_b * b);

  const auto make_graph = [&](EdgeKind kind_a, EdgeKind kind_b) {
    PoseGraph graph;
    graph.AddNode(Pose::Identity());
    graph.AddNode(MakePose({0.5, 0.5, 0.5}, 10.0, 5.0));
    graph.AddEdge({.from = 0,
                   .to = 1,
                   .T_from_to = Translation(a),
                   .information = TranslationInformation(information_a),
                   .kind = kind_a});
    graph.AddEdge({.from = 0,
                   .to = 1,
                   .T_from_to = Translation(b),
                   .information = TranslationInformation(information_b),
                   .kind = kind_b});
    return graph;
  };

  // the whitened residuals are 3 to 7 here, past the loop loss scale: the default config's
  // robust loss would move the answer if it touched these edges
  PoseGraph graph = make_graph(EdgeKind::kOdometry, EdgeKind::kWheelOdometry);
  EXPECT_TRUE(graph.Optimize({}).converged);
  EXPECT_LT((graph.pose(1).translation() - expected).norm(), 1e-7);
  EXPECT_LT(RotationErrorRad(graph.pose(1), Pose::Identity()), 1e-7);

  // the same two edges as loop closures do get the robust loss, and a different answer
  PoseGraph loops = make_graph(EdgeKind::kLoop, EdgeKind::kLoop);
  EXPECT_TRUE(loops.Optimize({}).converged);
  EXPECT_GT((loops.pose(1).translation() - expected).norm(), 0.01);
}

TEST(PoseGraph, RejectsBadEdges) {
  PoseGraph graph;
  graph.AddNode(Pose::Identity());
  graph.AddNode(Translation({1, 0, 0}));
  const auto edge = [](int from, int to) {
    return PoseGraphEdge{.from = from, .to = to};
  };
  EXPECT_THROW(graph.AddEdge(edge(0, 2)), std::invalid_argument);
  EXPECT_THROW(graph.AddEdge(edge(-1, 1)), std::invalid_argument);
  EXPECT_THROW(graph.AddEdge(edge(1, 1)), std::invalid_argument);

  PoseGraphEdge scaled = edge(0, 1);
  scaled.T_from_to.linear() *= 1.1;
  EXPECT_THROW(graph.AddEdge(scaled), std::invalid_argument);
  PoseGraphEdge not_finite = edge(0, 1);
  not_finite.information(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(graph.AddEdge(not_finite), std::invalid_argument);
  PoseGraphEdge indefinite = edge(0, 1);
  indefinite.information(4, 4) = -1.0;
  EXPECT_THROW(graph.AddEdge(indefinite), std::invalid_argument);
  PoseGraphEdge singular = edge(0, 1);
  singular.information.setZero();
  EXPECT_THROW(graph.AddEdge(singular), std::invalid_argument);
  PoseGraphEdge asymmetric = edge(0, 1);
  asymmetric.information(0, 1) = 0.5;
  EXPECT_THROW(graph.AddEdge(asymmetric), std::invalid_argument);
  EXPECT_TRUE(graph.edges().empty());

  graph.AddEdge(edge(0, 1));
  EXPECT_EQ(graph.edges().size(), 1u);
}

TEST(PoseGraph, RejectsBadNodeIdsAndPoses) {
  PoseGraph graph;
  graph.AddNode(Pose::Identity());
  EXPECT_THROW(graph.pose(1), std::out_of_range);
  EXPECT_THROW(graph.pose(-1), std::out_of_range);
  EXPECT_THROW(graph.SetPose(1, Pose::Identity()), std::out_of_range);
  Pose not_finite = Pose::Identity();
  not_finite.translation().x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(graph.AddNode(not_finite), std::invalid_argument);
  EXPECT_THROW(graph.SetPose(0, not_finite), std::invalid_argument);
  EXPECT_EQ(graph.num_nodes(), 1);
}

TEST(PoseGraph, WithoutEdgesLeavesThePosesAlone) {
  PoseGraph graph;
  graph.AddNode(Pose::Identity());
  graph.AddNode(Translation({1, 2, 3}));
  const PoseGraphSummary summary = graph.Optimize({});
  EXPECT_TRUE(summary.converged);
  EXPECT_FALSE(summary.poses_updated);
  EXPECT_EQ(summary.iterations, 0);
  EXPECT_EQ(graph.pose(1).translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(EdgeChi2, IsZeroAtTheMeasurement) {
  const Pose T_map_from = MakePose({1.0, 2.0, -0.5}, 120.0, 30.0);
  const PoseGraphEdge edge{.from = 0,
                           .to = 1,
                           .T_from_to = MakePose({0.3, -0.4, 0.1}, -60.0, 10.0),
                           .information = IsotropicInformation(0.01, 0.01)};
  EXPECT_NEAR(EdgeChi2(edge, T_map_from, T_map_from * edge.T_from_to), 0.0, 1e-18);
}

TEST(EdgeChi2, MatchesHandComputedOffsets) {
  const Pose T_map_from = MakePose({1.0, 2.0, -0.5}, 120.0, 30.0);
  PoseGraphEdge edge{.from = 0, .to = 1, .T_from_to = MakePose({0.3, -0.4, 0.1}, -60.0, 10.0)};
  edge.information.diagonal() << 100.0, 400.0, 25.0, 1.0, 4.0, 9.0;

  // `to` moved by d in `from`'s frame, rotation exact: the residual is [d; 0], so chi^2 is the
  // sum of information_ii d_i^2
  const Eigen::Vector3d d_from(0.1, -0.2, 0.3);
  Pose T_from_to_moved = edge.T_from_to;
  T_from_to_moved.translation() += d_from;
  EXPECT_NEAR(EdgeChi2(edge, T_map_from, T_map_from * T_from_to_moved),
              100.0 * 0.01 + 400.0 * 0.04 + 25.0 * 0.09,  // 19.25
              1e-9);

  // `to` turned 0.5 rad about its own z: chi^2 = 9 * 0.5^2, the angle itself and not 2 sin(0.25)
  const Pose T_turned = MakePose(Eigen::Vector3d::Zero(), 0.5 / kDeg);
  EXPECT_NEAR(EdgeChi2(edge, T_map_from, T_map_from * edge.T_from_to * T_turned), 2.25, 1e-9);
}

// a 40-node noisy loop with 5 closures to the first lap, seed 11
PoseGraph DeterminismGraph() {
  Rng rng(11);
  const Pose T_step = MakePose({0.5, 0.0, 0.02}, 36.0);  // 10 steps per lap
  const Matrix6d odometry_information = IsotropicInformation(0.02, 1.0 * kDeg);
  std::vector<Pose> truth = {Pose::Identity()};
  PoseGraph graph;
  graph.AddNode(truth[0]);
  for (int i = 1; i < 40; ++i) {
    truth.push_back(truth.back() * T_step);
    const Pose T_meas = Perturbed(T_step, &rng, 0.02, 1.0 * kDeg);
    graph.AddNode(graph.pose(i - 1) * T_meas);
    graph.AddEdge(
        {.from = i - 1, .to = i, .T_from_to = T_meas, .information = odometry_information});
  }
  for (int i = 12; i < 40; i += 6) {
    graph.AddEdge(LoopEdge(i, i % 10, truth[i].inverse() * truth[i % 10], odometry_information));
  }
  return graph;
}

TEST(PoseGraph, OptimisingTheSameGraphTwiceGivesTheSameBytes) {
  PoseGraph first = DeterminismGraph();
  PoseGraph second = DeterminismGraph();
  const PoseGraphSummary first_summary = first.Optimize({});
  const PoseGraphSummary second_summary = second.Optimize({});
  ASSERT_TRUE(first_summary.converged) << first_summary.message;
  EXPECT_EQ(first_summary.iterations, second_summary.iterations);
  EXPECT_EQ(first_summary.final_cost, second_summary.final_cost);
  for (int i = 0; i < first.num_nodes(); ++i) {
    EXPECT_EQ(std::memcmp(first.pose(i).data(), second.pose(i).data(), sizeof(double) * 16), 0)
        << "node " << i;
  }
}

}  // namespace
}  // namespace rgbdlab::slam
