#include "sim/robot/path_follower.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rgbdlab::sim {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kProfileStepM = 0.002;  // arc-length resolution of drive speed profiles
constexpr double kMinTurnRad = 1e-6;

Eigen::Vector2d Heading(double yaw_rad) {
  return {std::cos(yaw_rad), std::sin(yaw_rad)};
}

// position and heading at distance ds along a piece
void PointOnPiece(const Eigen::Vector2d& p0,
                  double heading0,
                  double kappa,
                  double ds,
                  Eigen::Vector2d* p,
                  double* heading) {
  if (std::abs(kappa) < 1e-12) {
    *p = p0 + ds * Heading(heading0);
    *heading = heading0;
    return;
  }
  const double th = kappa * ds;
  const Eigen::Vector2d left(-std::sin(heading0), std::cos(heading0));
  *p = p0 + (std::sin(th) / kappa) * Heading(heading0) + ((1.0 - std::cos(th)) / kappa) * left;
  *heading = heading0 + th;
}

}  // namespace

MotionLimits LimitsOf(const RobotConfig& config) {
  return {config.max_linear_mps,
          config.max_angular_dps * kDegToRad,
          config.max_linear_accel_mps2,
          config.max_angular_accel_dps2 * kDegToRad};
}

ReferencePath::ReferencePath(const std::vector<Waypoint>& path, const MotionLimits& limits)
    : limits_(limits) {
  if (path.size() < 2) throw std::invalid_argument("ReferencePath: path needs two waypoints");
  const auto pos = [&](size_t i) {
    return Eigen::Vector2d(path[i].x_m, path[i].y_m);
  };

  // start pose: on the first waypoint, facing its yaw or the next distinct waypoint
  Pose2 pose{path[0].x_m, path[0].y_m, 0.0};
  if (path[0].use_yaw) {
    pose.yaw_rad = WrapAngle(path[0].yaw_deg * kDegToRad);
  } else {
    const Eigen::Vector2d d = pos(1) - pos(0);
    pose.yaw_rad = std::atan2(d.y(), d.x());
  }
  start_ = pose;

  // walk the legs, collecting pieces of the current drive until a "spot" waypoint ends it
  std::vector<Piece> drive;
  Eigen::Vector2d leg_start = pos(0);  // where the next line starts (after a fillet)
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = pos(i - 1), b = pos(i);
    const Eigen::Vector2d d = b - a;
    if (d.norm() > 1e-9) {
      const double heading = std::atan2(d.y(), d.x());
      if (drive.empty()) AddTurn(pose, heading);
      // this leg ends at b, or at the start of the fillet around b
      Eigen::Vector2d line_end = b;
      Piece arc;
      bool has_arc = false;
      const bool last = i + 1 == path.size();
      if (path[i].turn == "arc" && !last && (pos(i + 1) - b).norm() > 1e-9) {
        const Eigen::Vector2d d2 = (pos(i + 1) - b).normalized();
        const Eigen::Vector2d d1 = d.normalized();
        const double phi = std::atan2(d1.x() * d2.y() - d1.y() * d2.x(), d1.dot(d2));
        if (std::abs(phi) > 1e-6) {
          const double r = path[i].arc_radius_m;
          const double tangent = r * std::tan(0.5 * std::abs(phi));
          if (!(tangent < (b - leg_start).norm() + 1e-9) ||
              !(tangent < (pos(i + 1) - b).norm() + 1e-9) ||
              std::abs(phi) > std::numbers::pi - 1e-3) {
            throw std::invalid_argument("RobotConfig::path[" + std::to_string(i) +
                                        "]: arc_radius_m is too large for the legs around it");
          }
          line_end = b - tangent * d1;
          arc = {line_end, heading, (phi > 0 ? 1.0 : -1.0) / r, r * std::abs(phi)};
          has_arc = true;
        }
      }
      const double line_length = (line_end - leg_start).norm();
      if (line_length > 1e-9) drive.push_back({leg_start, heading, 0.0, line_length});
      if (has_arc) {
        drive.push_back(arc);
        double heading_end = 0.0;
        PointOnPiece(
            arc.p0, arc.heading0_rad, arc.curvature_per_m, arc.length_m, &leg_start, &heading_end);
        pose = {leg_start.x(), leg_start.y(), WrapAngle(heading_end)};
        continue;  // the drive goes on through the fillet
      }
      // the drive stops at b
      AddDrive(std::move(drive));
      drive.clear();
      leg_start = b;
      pose = {b.x(), b.y(), heading};
    }
    if (path[i].use_yaw) AddTurn(pose, WrapAngle(path[i].yaw_deg * kDegToRad));
    pose.yaw_rad = path[i].use_yaw ? WrapAngle(path[i].yaw_deg * kDegToRad) : pose.yaw_rad;
  }
  if (!drive.empty()) AddDrive(std::move(drive));
  goal_ = pose;
}

void ReferencePath::AddTurn(const Pose2& at, double to_yaw_rad) {
  const double dyaw = WrapAngle(to_yaw_rad - at.yaw_rad);
  if (std::abs(dyaw) < kMinTurnRad) return;
  Motion m;
  m.is_turn = true;
  m.start = at;
  m.dyaw_rad = dyaw;
  // trapezoidal rate profile, or triangular when the turn is too short to reach omega
  const double D = std::abs(dyaw);
  const double w = limits_.omega_rps, alpha = limits_.alpha_rps2;
  if (D < w * w / alpha) {
    m.w_peak_rps = std::sqrt(D * alpha);
    m.t_ramp_s = m.w_peak_rps / alpha;
    m.duration_s = 2.0 * m.t_ramp_s;
  } else {
    m.w_peak_rps = w;
    m.t_ramp_s = w / alpha;
    m.duration_s = D / w + m.t_ramp_s;
  }
  m.t0_s = duration_s_;
  duration_s_ += m.duration_s;
  motions_.push_back(std::move(m));
}

void ReferencePath::AddDrive(std::vector<Piece> pieces) {
  if (pieces.empty()) return;
  Motion m;
  m.is_turn = false;
  double total = 0.0;
  for (const Piece& p : pieces) {
    m.piece_s0.push_back(total);
    total += p.length_m;
  }
  m.pieces = std::move(pieces);
  length_m_ += total;

  // speed limit per sample: v, and omega * r on arcs
  const int n = std::max(2, static_cast<int>(std::ceil(total / kProfileStepM)) + 1);
  const double ds = total / (n - 1);
  m.s_m.resize(n);
  m.v_mps.resize(n);
  size_t piece = 0;
  for (int i = 0; i < n; ++i) {
    const double s = ds * i;
    m.s_m[i] = s;
    while (piece + 1 < m.pieces.size() && s >= m.piece_s0[piece + 1]) ++piece;
    // a sample on a boundary takes the lower limit of both pieces
    double limit = limits_.v_mps;
    for (size_t k = 0; k < m.pieces.size(); ++k) {
      const double s0 = m.piece_s0[k], s1 = s0 + m.pieces[k].length_m;
      if (s < s0 - 1e-12 || s > s1 + 1e-12) continue;
      const double kappa = std::abs(m.pieces[k].curvature_per_m);
      if (kappa > 0.0) limit = std::min(limit, limits_.omega_rps / kappa);
    }
    m.v_mps[i] = limit;
  }
  m.v_mps.front() = 0.0;
  m.v_mps.back() = 0.0;
  // forward and backward passes: |dv^2/ds| <= 2 a
  for (int i = 1; i < n; ++i) {
    m.v_mps[i] = std::min(m.v_mps[i],
                          std::sqrt(m.v_mps[i - 1] * m.v_mps[i - 1] + 2.0 * limits_.a_mps2 * ds));
  }
  for (int i = n - 2; i >= 0; --i) {
    m.v_mps[i] = std::min(m.v_mps[i],
                          std::sqrt(m.v_mps[i + 1] * m.v_mps[i + 1] + 2.0 * limits_.a_mps2 * ds));
  }
  // time at each sample, constant acceleration between samples
  m.t_s.resize(n);
  m.t_s[0] = 0.0;
  for (int i = 1; i < n; ++i) {
    m.t_s[i] = m.t_s[i - 1] + 2.0 * ds / (m.v_mps[i - 1] + m.v_mps[i]);
  }
  m.duration_s = m.t_s.back();
  m.t0_s = duration_s_;
  duration_s_ += m.duration_s;
  motions_.push_back(std::move(m));
}

ReferenceSample ReferencePath::SampleDrive(const Motion& m, double t) const {
  // find the profile interval and solve s(t) with constant acceleration in it
  const auto it = std::upper_bound(m.t_s.begin(), m.t_s.end(), t);
  const size_t i = static_cast<size_t>(std::clamp<std::ptrdiff_t>(
      (it - m.t_s.begin()) - 1, 0, static_cast<std::ptrdiff_t>(m.t_s.size()) - 2));
  const double ds = m.s_m[i + 1] - m.s_m[i];
  const double v0 = m.v_mps[i], v1 = m.v_mps[i + 1];
  const double acc = (v1 * v1 - v0 * v0) / (2.0 * ds);
  const double tau = std::clamp(t - m.t_s[i], 0.0, m.t_s[i + 1] - m.t_s[i]);
  const double s = std::min(m.s_m[i] + v0 * tau + 0.5 * acc * tau * tau, m.s_m.back());
  const double v = std::max(0.0, v0 + acc * tau);

  size_t k = 0;
  while (k + 1 < m.pieces.size() && s >= m.piece_s0[k + 1]) ++k;
  const Piece& p = m.pieces[k];
  Eigen::Vector2d xy;
  double heading = 0.0;
  PointOnPiece(p.p0, p.heading0_rad, p.curvature_per_m, s - m.piece_s0[k], &xy, &heading);
  return {{xy.x(), xy.y(), WrapAngle(heading)}, v, v * p.curvature_per_m};
}

ReferenceSample ReferencePath::At(double t_s) const {
  if (motions_.empty() || t_s >= duration_s_) return {goal_, 0.0, 0.0};
  // the motion that covers t_s
  size_t k = 0;
  while (k + 1 < motions_.size() && t_s >= motions_[k + 1].t0_s) ++k;
  const Motion& m = motions_[k];
  const double t = std::max(0.0, t_s - m.t0_s);
  if (!m.is_turn) return SampleDrive(m, t);

  // trapezoidal turn: angle and rate
  const double alpha = limits_.alpha_rps2, w = m.w_peak_rps, tr = m.t_ramp_s;
  double angle = 0.0, rate = 0.0;
  if (t < tr) {
    angle = 0.5 * alpha * t * t;
    rate = alpha * t;
  } else if (t < m.duration_s - tr) {
    angle = 0.5 * alpha * tr * tr + w * (t - tr);
    rate = w;
  } else {
    const double tl = std::max(0.0, m.duration_s - t);
    angle = std::abs(m.dyaw_rad) - 0.5 * alpha * tl * tl;
    rate = alpha * tl;
  }
  const double sign = m.dyaw_rad > 0 ? 1.0 : -1.0;
  return {{m.start.x_m, m.start.y_m, WrapAngle(m.start.yaw_rad + sign * angle)}, 0.0, sign * rate};
}

Twist TrackUnicycle(const ReferenceSample& ref, const Pose2& pose, const FollowerConfig& gains) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const double dx = ref.pose.x_m - pose.x_m, dy = ref.pose.y_m - pose.y_m;
  const double ex = c * dx + s * dy, ey = -s * dx + c * dy;
  const double eyaw = WrapAngle(ref.pose.yaw_rad - pose.yaw_rad);
  const double v = ref.v_mps * std::cos(eyaw) + gains.k_along_per_s * ex;
  const double omega =
      ref.omega_rps + ref.v_mps * gains.k_cross_per_m2 * ey + gains.k_yaw_per_s * std::sin(eyaw);
  return {v, 0.0, omega};
}

Twist TrackHolonomic(const ReferenceSample& ref, const Pose2& pose, const FollowerConfig& gains) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  // reference velocity in the world, plus position feedback
  const double vx_w =
      ref.v_mps * std::cos(ref.pose.yaw_rad) + gains.k_along_per_s * (ref.pose.x_m - pose.x_m);
  const double vy_w =
      ref.v_mps * std::sin(ref.pose.yaw_rad) + gains.k_along_per_s * (ref.pose.y_m - pose.y_m);
  const double eyaw = WrapAngle(ref.pose.yaw_rad - pose.yaw_rad);
  return {c * vx_w + s * vy_w,
          -s * vx_w + c * vy_w,
          ref.omega_rps + gains.k_yaw_per_s * std::sin(eyaw)};
}

Twist LimitCommand(const Twist& wanted,
                   const Twist& previous,
                   const MotionLimits& limits,
                   double dt_s) {
  // speed limits: scale the translation, clamp the rotation
  Twist cmd = wanted;
  const double speed = cmd.head<2>().norm();
  if (speed > limits.v_mps) cmd.head<2>() *= limits.v_mps / speed;
  cmd[2] = std::clamp(cmd[2], -limits.omega_rps, limits.omega_rps);
  // acceleration limits
  Eigen::Vector2d dv = cmd.head<2>() - previous.head<2>();
  const double max_dv = limits.a_mps2 * dt_s;
  if (dv.norm() > max_dv) dv *= max_dv / dv.norm();
  const double max_dw = limits.alpha_rps2 * dt_s;
  const double dw = std::clamp(cmd[2] - previous[2], -max_dw, max_dw);
  return {previous[0] + dv[0], previous[1] + dv[1], previous[2] + dw};
}

}  // namespace rgbdlab::sim
