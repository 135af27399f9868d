// One step of the paper 003 EKF (8 states: predict over a non-uniform T_k, then the wheel
// odometry, visual pose and accelerometer updates) on a simulated noisy circle, against a plain
// constant-velocity linear Kalman filter of the same size in the same run (8 states, a 4-dof
// position update). Both report the fraction of a 30 Hz frame's 33 ms that a step costs.

#include <vector>

#include <Eigen/Cholesky>
#include <benchmark/benchmark.h>

#include "core/random.hpp"
#include "core/types.hpp"
#include "slam/fusion/ekf.hpp"

namespace rgbdlab::slam {
namespace {

constexpr int kSteps = 4096;
constexpr double kFrameBudgetS = 1.0 / 30.0;

struct Input {
  TimestampNs stamp_ns = 0;
  EkfMeasurements measurements;
};

// a circle at 0.3 m/s and 0.4 rad/s sampled every 25 to 45 ms, with measurement noise (seed 21)
std::vector<Input> CircleInputs() {
  Rng rng(21);
  EkfState truth = EkfState::Zero();
  truth[kEkfZ] = 0.3;
  truth[kEkfV] = 0.3;
  truth[kEkfOmega] = 0.4;
  std::vector<Input> inputs;
  TimestampNs t_ns = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double T_s = rng.Uniform(0.025, 0.045);
    t_ns += SecondsToNs(T_s);
    const Pose before = PoseOfState(truth);
    truth = CoordinatedTurnStep(truth, T_s);
    Input in;
    in.stamp_ns = t_ns;
    in.measurements.odometry_v_omega =
        VelocityFromOdometry(before, PoseOfState(truth), T_s) +
        Eigen::Vector2d(0.005 * rng.Gaussian(), 0.02 * rng.Gaussian());
    Pose visual = PoseOfState(truth);
    visual.translation() +=
        0.0166 * Eigen::Vector3d(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    in.measurements.T_map_body_visual = visual;
    in.measurements.accel_body_mps2 =
        Eigen::Vector3d(0.02 * rng.Gaussian(), 0.02 * rng.Gaussian(), 9.80665);
    inputs.push_back(in);
  }
  return inputs;
}

void SetCounters(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations());
  // elapsed time over (steps x 33 ms): the share of the frame budget one step takes
  state.counters["frame_budget_fraction"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kFrameBudgetS,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Arg 1: every measurement (the filter's step at 30 Hz); Arg 0: the visual pose only (the work
// closest to the baseline's)
void BM_EkfStep(benchmark::State& state) {
  std::vector<Input> inputs = CircleInputs();
  if (state.range(0) == 0) {
    for (Input& in : inputs) {
      in.measurements.odometry_v_omega.reset();
      in.measurements.accel_body_mps2.reset();
    }
  }
  Ekf ekf;
  size_t i = 0;
  TimestampNs offset_ns = 0;
  ekf.Initialize(0, Pose::Identity());
  for (auto _ : state) {
    const Input& in = inputs[i];
    const EkfStepSummary summary = ekf.Step(offset_ns + in.stamp_ns, in.measurements);
    benchmark::DoNotOptimize(summary);
    benchmark::DoNotOptimize(ekf.state().data());
    // the circle goes on past its last input: the time keeps increasing
    if (++i == inputs.size()) {
      i = 0;
      offset_ns += inputs.back().stamp_ns;
    }
  }
  SetCounters(state);
}
BENCHMARK(BM_EkfStep)->ArgName("all_measurements")->Arg(1)->Arg(0);

// the baseline: x = (X, Y, Z, yaw, and their rates), x+ = F x with F = [I T I; 0 I], white
// acceleration noise, a linear measurement of (X, Y, Z, yaw); the textbook update
class ConstantVelocityKf {
 public:
  using State = Eigen::Matrix<double, 8, 1>;
  using Matrix = Eigen::Matrix<double, 8, 8>;
  using Measurement = Eigen::Matrix<double, 4, 1>;

  ConstantVelocityKf() {
    P_.setIdentity();
    C_.setZero();
    C_.leftCols<4>().setIdentity();
    R_ = Eigen::Matrix<double, 4, 4>::Identity() * 0.0166 * 0.0166;
  }

  double Step(double T_s, const Measurement& y) {
    // predict
    Matrix F = Matrix::Identity();
    F.topRightCorner<4, 4>() = Eigen::Matrix4d::Identity() * T_s;
    Matrix Q = Matrix::Zero();
    const double q = 0.09;  // (0.3 m/s^2)^2
    Q.topLeftCorner<4, 4>().diagonal().setConstant(q * T_s * T_s * T_s / 3.0);
    Q.topRightCorner<4, 4>().diagonal().setConstant(q * T_s * T_s / 2.0);
    Q.bottomLeftCorner<4, 4>().diagonal().setConstant(q * T_s * T_s / 2.0);
    Q.bottomRightCorner<4, 4>().diagonal().setConstant(q * T_s);
    x_ = F * x_;
    P_ = F * P_ * F.transpose() + Q;
    // update
    const Measurement innovation = y - C_ * x_;
    const Eigen::Matrix<double, 8, 4> PCt = P_ * C_.transpose();
    const Eigen::LLT<Eigen::Matrix4d> llt(C_ * PCt + R_);
    const Eigen::Matrix<double, 8, 4> K = llt.solve(PCt.transpose()).transpose();
    x_ += K * innovation;
    P_ = (Matrix::Identity() - K * C_) * P_;
    return innovation.dot(llt.solve(innovation));
  }
  const State& state() const { return x_; }

 private:
  State x_ = State::Zero();
  Matrix P_;
  Eigen::Matrix<double, 4, 8> C_;
  Eigen::Matrix4d R_;
};

void BM_LinearKfStep(benchmark::State& state) {
  const std::vector<Input> inputs = CircleInputs();
  std::vector<double> T_s(inputs.size());
  std::vector<ConstantVelocityKf::Measurement> y(inputs.size());
  double yaw = 0.0;  // unwrapped: the linear filter has no angle wrap
  for (size_t k = 0; k < inputs.size(); ++k) {
    T_s[k] = NsToSeconds(inputs[k].stamp_ns - (k > 0 ? inputs[k - 1].stamp_ns : 0));
    const Pose& T = *inputs[k].measurements.T_map_body_visual;
    yaw += WrapAngle(RollPitchYaw(T.linear())[2] - yaw);
    y[k] << T.translation(), yaw;
  }
  ConstantVelocityKf kf;
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kf.Step(T_s[i], y[i]));
    benchmark::DoNotOptimize(kf.state().data());
    if (++i == inputs.size()) i = 0;
  }
  SetCounters(state);
}
BENCHMARK(BM_LinearKfStep);

}  // namespace
}  // namespace rgbdlab::slam

BENCHMARK_MAIN();
