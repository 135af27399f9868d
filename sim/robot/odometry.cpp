#include "sim/robot/odometry.hpp"

#include <cmath>
#include <numbers>

namespace rgbdlab::sim {

std::int64_t EncoderTicks(double wheel_angle_rad, int ticks_per_rev) {
  return static_cast<std::int64_t>(
      std::floor(wheel_angle_rad / (2.0 * std::numbers::pi) * ticks_per_rev));
}

OdometryModel MakeOdometryModel(const RobotConfig& config) {
  OdometryModel m;
  const OdometryConfig& o = config.odometry;
  m.omni = config.type == "omni";
  const double r = m.omni ? config.omni.wheel_radius_m : config.p3dx.wheel_radius_m;
  const double b = m.omni ? config.omni.wheel_distance_m : config.p3dx.wheel_separation_m;
  m.ticks_per_rev = m.omni ? config.omni.ticks_per_rev : config.p3dx.ticks_per_rev;
  for (int i = 0; i < 3; ++i) m.radius_m[i] = r * (1.0 + o.wheel_radius_error[i]);
  m.baseline_m = b * (1.0 + o.baseline_error);
  m.noise_m_per_sqrt_m = o.wheel_noise_m_per_sqrt_m;
  return m;
}

WheelOdometry::WheelOdometry(const OdometryModel& model, const Pose2& start, std::uint64_t seed)
    : model_(model), pose_(start), rng_(seed) {}

void WheelOdometry::Update(const std::array<std::int64_t, 3>& ticks) {
  // tick increments to noisy wheel distances
  const int n = model_.omni ? 3 : 2;
  Eigen::Vector3d d_m = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const double dtheta = static_cast<double>(ticks[i] - last_ticks_[i]) * 2.0 * std::numbers::pi /
                          model_.ticks_per_rev;
    d_m[i] = dtheta * model_.radius_m[i];
    if (model_.noise_m_per_sqrt_m > 0.0 && d_m[i] != 0.0) {
      d_m[i] += model_.noise_m_per_sqrt_m * std::sqrt(std::abs(d_m[i])) * rng_.Gaussian();
    }
  }
  last_ticks_ = ticks;
  // wheel distances to a body displacement, integrated as a constant twist over unit time
  if (model_.omni) {
    const Eigen::Vector3d twist = OmniForward(d_m, 1.0, model_.baseline_m);
    pose_ = Integrate(pose_, twist[0], twist[1], twist[2], 1.0);
  } else {
    const double ds = 0.5 * (d_m[0] + d_m[1]);
    const double dyaw = (d_m[1] - d_m[0]) / model_.baseline_m;
    pose_ = Integrate(pose_, ds, 0.0, dyaw, 1.0);
  }
}

Localizer::Localizer(const LocalizerConfig& config, std::uint64_t seed)
    : config_(config), rng_(seed), period_ns_(SecondsToNs(config.period_s)) {}

double Localizer::TruncatedGaussian(double sigma) {
  // rejection keeps the shape inside +-bound sigma; deterministic given the seed
  for (;;) {
    const double g = rng_.Gaussian();
    if (std::abs(g) <= config_.bound_sigma) return sigma * g;
  }
}

void Localizer::Update(TimestampNs t_ns, const Pose2& truth, const Pose2& odom) {
  if (!config_.enabled) return;
  if (t_ns >= next_correction_ns_) {
    // correction: the true pose plus bounded Gaussian error
    const double ex = TruncatedGaussian(config_.sigma_xy_m);
    const double ey = TruncatedGaussian(config_.sigma_xy_m);
    const double eyaw = TruncatedGaussian(config_.sigma_yaw_deg * std::numbers::pi / 180.0);
    pose_at_correction_ = {truth.x_m + ex, truth.y_m + ey, WrapAngle(truth.yaw_rad + eyaw)};
    odom_at_correction_ = odom;
    pose_ = pose_at_correction_;
    while (next_correction_ns_ <= t_ns) next_correction_ns_ += period_ns_;
    return;
  }
  // between corrections: the odometry increment since the last correction
  const Pose2 inv{0.0, 0.0, -odom_at_correction_.yaw_rad};
  const Pose2 dp_world{odom.x_m - odom_at_correction_.x_m, odom.y_m - odom_at_correction_.y_m, 0.0};
  const Pose2 dp_local = Compose(inv, dp_world);
  const Pose2 delta{
      dp_local.x_m, dp_local.y_m, WrapAngle(odom.yaw_rad - odom_at_correction_.yaw_rad)};
  pose_ = Compose(pose_at_correction_, delta);
}

}  // namespace rgbdlab::sim
