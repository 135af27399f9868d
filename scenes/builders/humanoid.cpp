#include "scenes/builders/humanoid.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

#include "scenes/primitives.hpp"

namespace rgbdlab::scenes {
namespace {

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// a limb of `length` hanging from `pivot`, swung by `swing_rad` about the y axis
Eigen::Isometry3d Limb(const Eigen::Vector3d& pivot, double length, double swing_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = pivot;
  T.rotate(Eigen::AngleAxisd(swing_rad, Eigen::Vector3d::UnitY()));
  T.translate(Eigen::Vector3d(0, 0, -0.5 * length));
  return T;
}

}  // namespace

std::optional<std::string> HumanoidConfig::Validate() const {
  if (!(height_m > 0.3 && height_m <= 3.0)) return "HumanoidConfig::height_m must be in (0.3, 3]";
  if (!(stride_deg >= 0.0 && stride_deg <= 90.0)) {
    return "HumanoidConfig::stride_deg must be in [0, 90]";
  }
  if (segments < 4) return "HumanoidConfig::segments must be >= 4";
  if (!(texture_scale_m > 0.0)) return "HumanoidConfig::texture_scale_m must be > 0";
  return std::nullopt;
}

TriangleMesh MakeHumanoid(const HumanoidConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  // proportions of a 1.75 m adult [m], scaled uniformly
  const double s = config.height_m / 1.75;
  const UvMapping uv{.scale_m = config.texture_scale_m / s, .fit = false};
  const int seg = config.segments;
  const double swing = 0.5 * config.stride_deg * std::numbers::pi / 180.0;
  TriangleMesh unit;

  // legs and feet, swung about the hips in opposite directions
  const double hip_z = 0.92, leg_length = 0.85, leg_r = 0.07, hip_y = 0.1;
  for (const double side : {1.0, -1.0}) {
    const double leg_swing = side * swing;
    const Eigen::Vector3d hip(0.0, side * hip_y, hip_z);
    const Eigen::Isometry3d T_leg = Limb(hip, leg_length, leg_swing);
    AppendMesh(&unit, MakeCylinder(leg_r, leg_length, seg, uv), T_leg);
    // the foot under the ankle, flat on the floor
    const Eigen::Vector3d ankle = hip + Eigen::AngleAxisd(leg_swing, Eigen::Vector3d::UnitY()) *
                                            Eigen::Vector3d(0, 0, -leg_length);
    AppendMesh(&unit,
               MakeBox(Eigen::Vector3d(0.26, 0.10, 0.07), uv),
               At(ankle.x() + 0.05, ankle.y(), std::max(0.035, ankle.z() - 0.035)));
  }
  // pelvis, torso, shoulders, neck, head
  AppendMesh(&unit, MakeBox(Eigen::Vector3d(0.22, 0.34, 0.18), uv), At(0.0, 0.0, 0.97));
  AppendMesh(&unit, MakeBox(Eigen::Vector3d(0.24, 0.38, 0.44), uv), At(0.0, 0.0, 1.28));
  AppendMesh(&unit, MakeBox(Eigen::Vector3d(0.20, 0.46, 0.08), uv), At(0.0, 0.0, 1.46));
  AppendMesh(&unit, MakeCylinder(0.05, 0.10, seg, uv), At(0.0, 0.0, 1.53));
  AppendMesh(
      &unit, MakeSphere(0.11, seg, uv, Eigen::Vector3d(1.0, 0.85, 1.0)), At(0.01, 0.0, 1.64));
  // arms swing opposite to the legs; hands at their ends
  const double shoulder_z = 1.46, arm_length = 0.62, arm_r = 0.045, shoulder_y = 0.26;
  for (const double side : {1.0, -1.0}) {
    const double arm_swing = -side * swing;
    const Eigen::Vector3d shoulder(0.0, side * shoulder_y, shoulder_z);
    AppendMesh(
        &unit, MakeCylinder(arm_r, arm_length, seg, uv), Limb(shoulder, arm_length, arm_swing));
    const Eigen::Vector3d wrist =
        shoulder + Eigen::AngleAxisd(arm_swing, Eigen::Vector3d::UnitY()) *
                       Eigen::Vector3d(0, 0, -arm_length - 0.04);
    AppendMesh(&unit, MakeSphere(0.05, seg, uv), At(wrist.x(), wrist.y(), wrist.z()));
  }

  // scale the adult to the requested height
  for (Eigen::Vector3f& p : unit.vertices) p *= static_cast<float>(s);
  return unit;
}

}  // namespace rgbdlab::scenes
