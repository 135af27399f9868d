#include "sim/robot/robot_rig.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <btBulletCollisionCommon.h>
#include <btBulletDynamicsCommon.h>

#include "core/random.hpp"
#include "sim/robot/kinematics.hpp"
#include "sim/robot/odometry.hpp"
#include "sim/robot/path_follower.hpp"

#ifndef BT_USE_DOUBLE_PRECISION
#error "sim/robot needs Bullet's double-precision build: link rgbdlab::bullet"
#endif

namespace rgbdlab::sim {

namespace {

constexpr double kGravityMps2 = 9.81;
constexpr double kFloorTolM = 0.01;     // triangles this close to the floor and level are "floor"
constexpr double kPenetrationM = 1e-4;  // contacts deeper than this count as wall contacts
// a hinge's angle and motor rate count the chassis (body A) relative to the wheel (body B) about
// the axle; forward rolling about +y is negative for Bullet
constexpr double kHingeSign = -1.0;

// collision groups: wheels and caster touch only the floor, the body touches floor and walls
constexpr int kFloorGroup = 1;
constexpr int kWallGroup = 2;
constexpr int kBodyGroup = 4;
constexpr int kWheelGroup = 8;

btVector3 Bt(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

Pose FromBt(const btTransform& t) {
  Pose T = Pose::Identity();
  const btMatrix3x3& b = t.getBasis();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = b[r][c];
  }
  const btVector3& o = t.getOrigin();
  T.translation() = Eigen::Vector3d(o.x(), o.y(), o.z());
  return T;
}

btTransform ToBt(const Pose& T) {
  const Eigen::Matrix3d& R = T.linear();
  btMatrix3x3 b(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
  return btTransform(b, Bt(T.translation()));
}

Pose Translation(const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.translation() = t;
  return T;
}

// the scene's walls and furniture: every triangle that is not level floor
std::unique_ptr<btTriangleMesh> WallMesh(const std::vector<Eigen::Vector3f>& vertices,
                                         const std::vector<Eigen::Vector3i>& triangles,
                                         double floor_z_m) {
  auto mesh = std::make_unique<btTriangleMesh>(true, false);
  const int n = static_cast<int>(vertices.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    const Eigen::Vector3i& t = triangles[i];
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) {
      throw std::invalid_argument("RobotRig: triangle " + std::to_string(i) +
                                  " indexes a vertex out of range");
    }
    const Eigen::Vector3d a = vertices[t[0]].cast<double>(), b = vertices[t[1]].cast<double>(),
                          c = vertices[t[2]].cast<double>();
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    if (normal.norm() < 1e-12) continue;  // degenerate
    const bool level = std::abs(normal.normalized().z()) > 0.999;
    const bool at_floor = std::abs(a.z() - floor_z_m) < kFloorTolM &&
                          std::abs(b.z() - floor_z_m) < kFloorTolM &&
                          std::abs(c.z() - floor_z_m) < kFloorTolM;
    if (level && at_floor) continue;
    mesh->addTriangle(Bt(a), Bt(b), Bt(c));
  }
  return mesh;
}

// the physical robot behind the rig: takes a body twist command, advances one tick
class Body {
 public:
  virtual ~Body() = default;
  virtual void Step(const Twist& command, double dt_s) = 0;
  virtual Pose T_world_body() const = 0;
  virtual Eigen::Vector2d speed() const = 0;               // (planar speed, yaw rate), true
  virtual std::array<double, 3> wheel_angles() const = 0;  // unwrapped [rad]
  virtual bool in_wall_contact() const = 0;
};

// the P3-DX in Bullet: chassis, two wheels on hinge motors, a ball caster
class P3dxBody : public Body {
 public:
  P3dxBody(const RobotConfig& config, const Pose2& start, btTriangleMesh* walls)
      : c_(config.p3dx), config_(config) {
    world_ = std::make_unique<btDiscreteDynamicsWorld>(
        &dispatcher_, &broadphase_, &solver_, &collision_config_);
    world_->setGravity(btVector3(0, 0, -kGravityMps2));
    // two friction directions per contact: with one, the iterative solver lets the tyres creep
    // (about 1e-3 of the distance in yaw), which would swamp the odometry error model
    world_->getSolverInfo().m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;

    // floor plane and walls
    floor_shape_ = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), config.floor_z_m);
    floor_ = AddBody(floor_shape_.get(),
                     0.0,
                     btVector3(0, 0, 0),
                     btTransform::getIdentity(),
                     kFloorGroup,
                     kBodyGroup | kWheelGroup,
                     1.0);
    if (walls->getNumTriangles() > 0) {
      wall_shape_ = std::make_unique<btBvhTriangleMeshShape>(walls, true);
      walls_ = AddBody(wall_shape_.get(),
                       0.0,
                       btVector3(0, 0, 0),
                       btTransform::getIdentity(),
                       kWallGroup,
                       kBodyGroup,
                       0.5);
    }

    // chassis: a box from the clearance to the top, in a frame at the centre of mass
    const Pose T_world_body0 = Translation({0, 0, config.floor_z_m}) * ToPose(start);
    com_body_ = Eigen::Vector3d(c_.com_x_m, 0.0, c_.com_z_m);
    const Eigen::Vector3d box_center(c_.box_x_m, 0.0, 0.5 * (c_.clearance_m + c_.height_m));
    box_shape_ = std::make_unique<btBoxShape>(
        btVector3(0.5 * c_.length_m, 0.5 * c_.width_m, 0.5 * (c_.height_m - c_.clearance_m)));
    chassis_shape_ = std::make_unique<btCompoundShape>();
    chassis_shape_->addChildShape(
        btTransform(btMatrix3x3::getIdentity(), Bt(box_center - com_body_)), box_shape_.get());
    btVector3 chassis_inertia;
    box_shape_->calculateLocalInertia(c_.chassis_mass_kg, chassis_inertia);
    chassis_ = AddBody(chassis_shape_.get(),
                       c_.chassis_mass_kg,
                       chassis_inertia,
                       ToBt(T_world_body0 * Translation(com_body_)),
                       kBodyGroup,
                       kFloorGroup | kWallGroup,
                       0.5);

    // wheels: spheres of the tyre radius, so that the contact lies under the wheel centre
    const double r = c_.wheel_radius_m, m = c_.wheel_mass_kg;
    wheel_shape_ = std::make_unique<btSphereShape>(r);
    // isotropic, with the disc's spin inertia: a disc's smaller tilt inertia makes Bullet's
    // implicit gyroscopic term tilt the spinning wheels on their hinges until they crab
    const double spin_inertia = 0.5 * m * r * r;
    const btVector3 wheel_inertia(spin_inertia, spin_inertia, spin_inertia);
    for (int i = 0; i < 2; ++i) {
      const double side = i == 0 ? 1.0 : -1.0;  // left, right
      const Eigen::Vector3d center_body(0.0, side * 0.5 * c_.wheel_separation_m, r);
      wheels_[i] = AddBody(wheel_shape_.get(),
                           m,
                           wheel_inertia,
                           ToBt(T_world_body0 * Translation(center_body)),
                           kWheelGroup,
                           kFloorGroup,
                           c_.wheel_friction);
      hinges_[i] = std::make_unique<btHingeConstraint>(*chassis_,
                                                       *wheels_[i],
                                                       Bt(center_body - com_body_),
                                                       btVector3(0, 0, 0),
                                                       btVector3(0, 1, 0),
                                                       btVector3(0, 1, 0));
      world_->addConstraint(hinges_[i].get(), true);
      last_hinge_rad_[i] = hinges_[i]->getHingeAngle();
    }

    // caster: a frictionless ball on a ball joint
    caster_shape_ = std::make_unique<btSphereShape>(c_.caster_radius_m);
    const double caster_mass_kg = 0.2;
    btVector3 caster_inertia;
    caster_shape_->calculateLocalInertia(caster_mass_kg, caster_inertia);
    const Eigen::Vector3d caster_body(c_.caster_x_m, 0.0, c_.caster_radius_m);
    caster_ = AddBody(caster_shape_.get(),
                      caster_mass_kg,
                      caster_inertia,
                      ToBt(T_world_body0 * Translation(caster_body)),
                      kWheelGroup,
                      kFloorGroup,
                      0.0);
    caster_joint_ = std::make_unique<btPoint2PointConstraint>(
        *chassis_, *caster_, Bt(caster_body - com_body_), btVector3(0, 0, 0));
    world_->addConstraint(caster_joint_.get(), true);
  }

  ~P3dxBody() override {
    world_->removeConstraint(caster_joint_.get());
    for (auto& h : hinges_) world_->removeConstraint(h.get());
    for (auto& b : bodies_) {
      world_->removeRigidBody(b.get());
      delete b->getMotionState();
    }
  }

  void Step(const Twist& command, double dt_s) override {
    // wheel rates for the commanded twist; the motors track them within their torque
    const Eigen::Vector2d rate =
        DiffDriveInverse(command[0], command[2], c_.wheel_radius_m, c_.wheel_separation_m);
    for (int i = 0; i < 2; ++i) {
      hinges_[i]->enableAngularMotor(true, kHingeSign * rate[i], c_.max_wheel_torque_nm * dt_s);
    }
    world_->stepSimulation(dt_s, 0);
    // unwrap the hinge angles into wheel angles (forward rolling is positive)
    for (int i = 0; i < 2; ++i) {
      const double a = hinges_[i]->getHingeAngle();
      wheel_rad_[i] += kHingeSign * WrapAngle(a - last_hinge_rad_[i]);
      last_hinge_rad_[i] = a;
    }
  }

  Pose T_world_body() const override {
    return FromBt(chassis_->getCenterOfMassTransform()) * Translation(-com_body_);
  }

  Eigen::Vector2d speed() const override {
    const btVector3 v_com = chassis_->getLinearVelocity();
    const btVector3 w = chassis_->getAngularVelocity();
    const Eigen::Vector3d p_origin = T_world_body().translation();
    const btVector3 r = Bt(p_origin) - chassis_->getCenterOfMassPosition();
    const btVector3 v = v_com + w.cross(r);
    return {std::hypot(v.x(), v.y()), w.z()};
  }

  std::array<double, 3> wheel_angles() const override {
    return {wheel_rad_[0], wheel_rad_[1], 0.0};
  }

  bool in_wall_contact() const override {
    if (walls_ == nullptr) return false;
    const int n = dispatcher_.getNumManifolds();
    for (int i = 0; i < n; ++i) {
      const btPersistentManifold* m = dispatcher_.getManifoldByIndexInternal(i);
      const bool pair = (m->getBody0() == chassis_ && m->getBody1() == walls_) ||
                        (m->getBody0() == walls_ && m->getBody1() == chassis_);
      if (!pair) continue;
      for (int k = 0; k < m->getNumContacts(); ++k) {
        if (m->getContactPoint(k).getDistance() < -kPenetrationM) return true;
      }
    }
    return false;
  }

 private:
  btRigidBody* AddBody(btCollisionShape* shape,
                       double mass,
                       const btVector3& inertia,
                       const btTransform& pose,
                       int group,
                       int mask,
                       double friction) {
    btRigidBody::btRigidBodyConstructionInfo info(
        mass, new btDefaultMotionState(pose), shape, inertia);
    info.m_friction = friction;
    info.m_rollingFriction = 0.0;
    info.m_restitution = 0.0;
    bodies_.push_back(std::make_unique<btRigidBody>(info));
    btRigidBody* body = bodies_.back().get();
    if (mass > 0.0) body->setActivationState(DISABLE_DEACTIVATION);
    world_->addRigidBody(body, group, mask);
    return body;
  }

  P3dxConfig c_;
  RobotConfig config_;
  // declared in construction order; the world goes first on destruction
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_{&collision_config_};
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  std::unique_ptr<btStaticPlaneShape> floor_shape_;
  std::unique_ptr<btBvhTriangleMeshShape> wall_shape_;
  std::unique_ptr<btBoxShape> box_shape_;
  std::unique_ptr<btCompoundShape> chassis_shape_;
  std::unique_ptr<btSphereShape> wheel_shape_;
  std::unique_ptr<btSphereShape> caster_shape_;
  std::vector<std::unique_ptr<btRigidBody>> bodies_;
  std::array<std::unique_ptr<btHingeConstraint>, 2> hinges_;
  std::unique_ptr<btPoint2PointConstraint> caster_joint_;
  std::unique_ptr<btDiscreteDynamicsWorld> world_;
  btRigidBody* floor_ = nullptr;
  btRigidBody* walls_ = nullptr;
  btRigidBody* chassis_ = nullptr;
  std::array<btRigidBody*, 2> wheels_{nullptr, nullptr};
  btRigidBody* caster_ = nullptr;
  Eigen::Vector3d com_body_;
  std::array<double, 2> last_hinge_rad_{0.0, 0.0};
  std::array<double, 2> wheel_rad_{0.0, 0.0};
};

// the omni robot: a kinematic base that integrates the commanded twist and stops at walls
class OmniBody : public Body {
 public:
  OmniBody(const RobotConfig& config, const Pose2& start, btTriangleMesh* walls)
      : c_(config.omni), floor_z_m_(config.floor_z_m), pose_(start) {
    world_ = std::make_unique<btCollisionWorld>(&dispatcher_, &broadphase_, &collision_config_);
    if (walls->getNumTriangles() > 0) {
      wall_shape_ = std::make_unique<btBvhTriangleMeshShape>(walls, true);
      walls_.setCollisionShape(wall_shape_.get());
      world_->addCollisionObject(&walls_, kWallGroup, kBodyGroup);
    }
    // a cylinder lifted 2 cm off the floor so that floor-level objects do not stop it
    const double h = c_.body_height_m - 0.02;
    body_shape_ =
        std::make_unique<btCylinderShapeZ>(btVector3(c_.body_radius_m, c_.body_radius_m, 0.5 * h));
    body_.setCollisionShape(body_shape_.get());
    body_.setWorldTransform(Placement(pose_));
    world_->addCollisionObject(&body_, kBodyGroup, kWallGroup);
  }

  ~OmniBody() override {
    world_->removeCollisionObject(&body_);
    if (wall_shape_) world_->removeCollisionObject(&walls_);
  }

  void Step(const Twist& command, double dt_s) override {
    // move to the integrated pose unless the body would penetrate a wall there
    const Pose2 next = Integrate(pose_, command[0], command[1], command[2], dt_s);
    blocked_ = wall_shape_ && Penetrates(next);
    twist_ = blocked_ ? Twist::Zero() : command;
    if (blocked_) return;
    pose_ = next;
    const Eigen::Vector3d rates = OmniInverse(twist_, c_.wheel_radius_m, c_.wheel_distance_m);
    for (int i = 0; i < 3; ++i) wheel_rad_[i] += rates[i] * dt_s;
  }

  Pose T_world_body() const override { return Translation({0, 0, floor_z_m_}) * ToPose(pose_); }
  Eigen::Vector2d speed() const override { return {twist_.head<2>().norm(), twist_[2]}; }
  std::array<double, 3> wheel_angles() const override { return wheel_rad_; }
  bool in_wall_contact() const override { return blocked_; }

 private:
  struct DeepestContact : btCollisionWorld::ContactResultCallback {
    double min_distance_m = 0.0;
    btScalar addSingleResult(btManifoldPoint& cp,
                             const btCollisionObjectWrapper*,
                             int,
                             int,
                             const btCollisionObjectWrapper*,
                             int,
                             int) override {
      min_distance_m = std::min(min_distance_m, static_cast<double>(cp.getDistance()));
      return 0;
    }
  };

  btTransform Placement(const Pose2& p) const {
    const double h = c_.body_height_m - 0.02;
    return ToBt(Translation({0, 0, floor_z_m_ + 0.02 + 0.5 * h}) * ToPose(p));
  }

  bool Penetrates(const Pose2& p) {
    body_.setWorldTransform(Placement(p));
    DeepestContact result;
    result.m_collisionFilterGroup = kBodyGroup;
    result.m_collisionFilterMask = kWallGroup;
    world_->contactTest(&body_, result);
    body_.setWorldTransform(Placement(pose_));
    return result.min_distance_m < -kPenetrationM;
  }

  OmniConfig c_;
  double floor_z_m_;
  Pose2 pose_;
  Twist twist_ = Twist::Zero();
  bool blocked_ = false;
  std::array<double, 3> wheel_rad_{0.0, 0.0, 0.0};
  btDefaultCollisionConfiguration collision_config_;
  btCollisionDispatcher dispatcher_{&collision_config_};
  btDbvtBroadphase broadphase_;
  std::unique_ptr<btBvhTriangleMeshShape> wall_shape_;
  std::unique_ptr<btCylinderShapeZ> body_shape_;
  btCollisionObject walls_;
  btCollisionObject body_;
  std::unique_ptr<btCollisionWorld> world_;
};

}  // namespace

struct RobotRig::Impl {
  RobotConfig config;
  MotionLimits limits;
  ReferencePath reference;
  std::unique_ptr<btTriangleMesh> walls;
  std::unique_ptr<Body> body;
  OdometryModel odometry_model;
  WheelOdometry odometry;
  Localizer localizer;
  Pose T_body_kinect;
  double dt_s;
  std::int64_t tick = 0;
  Twist command = Twist::Zero();
  RobotSummary summary;
  bool finished = false;
  Pose2 last_truth;

  Impl(const RobotConfig& c,
       const std::vector<Eigen::Vector3f>& vertices,
       const std::vector<Eigen::Vector3i>& triangles,
       std::uint64_t seed)
      : config(c),
        limits(LimitsOf(c)),
        reference(c.path, limits),
        walls(WallMesh(vertices, triangles, c.floor_z_m)),
        odometry_model(MakeOdometryModel(c)),
        odometry(odometry_model, reference.start(), DeriveSeed(seed, c.odometry.seed_stream)),
        localizer(c.localizer, DeriveSeed(seed, c.localizer.seed_stream)),
        T_body_kinect(KinectMount(c)),
        dt_s(1.0 / c.physics_hz),
        last_truth(reference.start()) {
    if (c.type == "omni") {
      body = std::make_unique<OmniBody>(c, reference.start(), walls.get());
    } else {
      body = std::make_unique<P3dxBody>(c, reference.start(), walls.get());
    }
    localizer.Update(0, reference.start(), odometry.pose());
  }

  static TimestampNs TickTime(std::int64_t tick, int hz) { return tick * 1'000'000'000 / hz; }

  Pose2 Feedback(const Pose2& truth) const {
    if (config.follower.feedback == "truth") return truth;
    if (localizer.pose()) return *localizer.pose();
    return odometry.pose();
  }

  void Tick() {
    const double t_s = static_cast<double>(tick) / config.physics_hz;
    const Pose2 truth = ToPose2(body->T_world_body());
    const Pose2 feedback = Feedback(truth);

    // command: track the reference within the speed and acceleration limits
    const ReferenceSample ref = reference.At(t_s);
    const Twist wanted = config.type == "omni" ? TrackHolonomic(ref, feedback, config.follower)
                                               : TrackUnicycle(ref, feedback, config.follower);
    command = LimitCommand(wanted, command, limits, dt_s);

    // physics
    body->Step(command, dt_s);
    ++tick;
    const TimestampNs t_ns = TickTime(tick, config.physics_hz);

    // sensing: encoders, odometry, localizer
    const std::array<double, 3> angles = body->wheel_angles();
    const int tpr = odometry_model.ticks_per_rev;
    odometry.Update(
        {EncoderTicks(angles[0], tpr), EncoderTicks(angles[1], tpr), EncoderTicks(angles[2], tpr)});
    const Pose T_world_body = body->T_world_body();
    const Pose2 truth_now = ToPose2(T_world_body);
    localizer.Update(t_ns, truth_now, odometry.pose());

    // bookkeeping and the stop rule
    ++summary.ticks;
    if (body->in_wall_contact()) ++summary.wall_contact_ticks;
    summary.distance_m +=
        std::hypot(truth_now.x_m - last_truth.x_m, truth_now.y_m - last_truth.y_m);
    last_truth = truth_now;
    if (!T_world_body.matrix().allFinite()) {
      summary.diverged = true;
      finished = true;
      return;
    }
    if (!finished && t_s >= reference.duration_s()) {
      const Pose2 at = Feedback(truth_now);
      const Pose2& goal = reference.goal();
      const double dist = std::hypot(at.x_m - goal.x_m, at.y_m - goal.y_m);
      const double dyaw = std::abs(WrapAngle(at.yaw_rad - goal.yaw_rad));
      if (dist < config.follower.goal_tolerance_m &&
          dyaw < config.follower.goal_tolerance_deg * std::numbers::pi / 180.0) {
        summary.path_completed = true;
        finished = true;
      } else if (t_s >= reference.duration_s() + config.follower.timeout_s) {
        summary.timed_out = true;
        finished = true;
      }
    }
  }
};

RobotRig::RobotRig(const RobotConfig& config,
                   const std::vector<Eigen::Vector3f>& world_vertices,
                   const std::vector<Eigen::Vector3i>& world_triangles,
                   std::uint64_t seed) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  impl_ = std::make_unique<Impl>(config, world_vertices, world_triangles, seed);
}

RobotRig::~RobotRig() = default;

void RobotRig::StepTo(TimestampNs t_ns) {
  if (impl_->summary.diverged) return;
  while (Impl::TickTime(impl_->tick + 1, impl_->config.physics_hz) <= t_ns) {
    impl_->Tick();
    if (impl_->summary.diverged) return;
  }
}

TimestampNs RobotRig::now_ns() const {
  return Impl::TickTime(impl_->tick, impl_->config.physics_hz);
}
bool RobotRig::finished() const {
  return impl_->finished;
}
Pose RobotRig::T_world_body() const {
  return impl_->body->T_world_body();
}
Pose RobotRig::T_odom_body() const {
  return Translation({0, 0, impl_->config.floor_z_m}) * ToPose(impl_->odometry.pose());
}
std::optional<Pose> RobotRig::T_map_body_localizer() const {
  if (!impl_->localizer.pose()) return std::nullopt;
  return Translation({0, 0, impl_->config.floor_z_m}) * ToPose(*impl_->localizer.pose());
}
Pose RobotRig::T_body_kinect() const {
  return impl_->T_body_kinect;
}
Eigen::Vector2d RobotRig::body_speed() const {
  return impl_->body->speed();
}
RobotSummary RobotRig::summary() const {
  return impl_->summary;
}
const RobotConfig& RobotRig::config() const {
  return impl_->config;
}

}  // namespace rgbdlab::sim
