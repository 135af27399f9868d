#include "core/geometry/embree_scene.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rgbdlab::geometry {
namespace {

// the unit square [0, 1]^2 in the plane z = 2, as two triangles (0: lower right, 1: upper left)
TriangleMeshScene UnitSquareAtZ2() {
  return TriangleMeshScene({{0, 0, 2}, {1, 0, 2}, {1, 1, 2}, {0, 1, 2}}, {{0, 1, 2}, {0, 2, 3}});
}

TEST(TriangleMeshScene, ARayHitsThePlaneAtItsDistanceAlongTheRay) {
  const TriangleMeshScene square = UnitSquareAtZ2();
  // straight up from the origin's column through (0.75, 0.25): triangle 0, 2 m away
  const EmbreeRayHit up = square.Intersect({0.75f, 0.25f, 0.0f}, {0, 0, 1}, 10.0f);
  ASSERT_TRUE(up.hit());
  EXPECT_FLOAT_EQ(up.distance_m, 2.0f);
  EXPECT_EQ(up.primitive_id, 0u);
  EXPECT_NEAR(std::abs(up.geometric_normal.normalized().z()), 1.0, 1e-6);
  // at 45 deg in the x-z plane from (0, 0.5, 1): hits (1, 0.5, 2) after sqrt(2) m, triangle 0
  const Eigen::Vector3f diagonal = Eigen::Vector3f(1, 0, 1).normalized();
  const EmbreeRayHit slanted = square.Intersect({-0.0f, 0.5f, 1.0f}, diagonal, 10.0f);
  ASSERT_TRUE(slanted.hit());
  EXPECT_NEAR(slanted.distance_m, std::sqrt(2.0f), 1e-5f);
  // (0.25, 0.75) lies in triangle 1
  EXPECT_EQ(square.Intersect({0.25f, 0.75f, 5.0f}, {0, 0, -1}, 10.0f).primitive_id, 1u);
}

TEST(TriangleMeshScene, ARayMissesBesideOrShortOfThePlane) {
  const TriangleMeshScene square = UnitSquareAtZ2();
  EXPECT_FALSE(square.Intersect({1.5f, 0.5f, 0.0f}, {0, 0, 1}, 10.0f).hit());   // beside
  EXPECT_FALSE(square.Intersect({0.5f, 0.5f, 0.0f}, {0, 0, 1}, 1.9f).hit());    // short
  EXPECT_FALSE(square.Intersect({0.5f, 0.5f, 0.0f}, {0, 0, -1}, 10.0f).hit());  // away
}

TEST(TriangleMeshScene, ClosestIsTheDistanceToTheFaceEdgeOrCorner) {
  const TriangleMeshScene square = UnitSquareAtZ2();
  const float inf = std::numeric_limits<float>::infinity();
  // above the face: the height
  const ClosestTriangle face = square.Closest({0.8f, 0.1f, 2.5f}, inf);
  EXPECT_NEAR(face.distance_m, 0.5f, 1e-6f);
  EXPECT_EQ(face.triangle, 0);
  // beside the edge x = 1, 0.3 m out and 0.4 m up: 0.5 m to the edge
  EXPECT_NEAR(square.Closest({1.3f, 0.5f, 2.4f}, inf).distance_m, 0.5f, 1e-6f);
  // off the corner (0, 0, 2) by (-1, -2, 2): 3 m
  EXPECT_NEAR(square.Closest({-1.0f, -2.0f, 4.0f}, inf).distance_m, 3.0f, 1e-6f);
}

TEST(TriangleMeshScene, ClosestFindsNothingBeyondTheRadius) {
  const TriangleMeshScene square = UnitSquareAtZ2();
  const ClosestTriangle none = square.Closest({0.5f, 0.5f, 3.0f}, 0.9f);
  EXPECT_EQ(none.triangle, -1);
  EXPECT_EQ(none.distance_m, std::numeric_limits<float>::infinity());
  EXPECT_NEAR(square.Closest({0.5f, 0.5f, 3.0f}, 1.1f).distance_m, 1.0f, 1e-6f);
}

TEST(ClosestPointOnTriangle, ProjectsInsideAndClampsToEdgesAndCorners) {
  const Eigen::Vector3f a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_TRUE(ClosestPointOnTriangle({0.5f, 0.5f, 3.0f}, a, b, c)
                  .isApprox(Eigen::Vector3f(0.5f, 0.5f, 0.0f)));
  EXPECT_TRUE(ClosestPointOnTriangle({1.0f, -1.0f, 0.0f}, a, b, c)
                  .isApprox(Eigen::Vector3f(1.0f, 0.0f, 0.0f)));  // below edge ab
  EXPECT_TRUE(ClosestPointOnTriangle({2.0f, 2.0f, 0.0f}, a, b, c)
                  .isApprox(Eigen::Vector3f(1.0f, 1.0f, 0.0f)));  // beyond the hypotenuse
  EXPECT_EQ(ClosestPointOnTriangle({-1.0f, -1.0f, 1.0f}, a, b, c), a);
  EXPECT_EQ(ClosestPointOnTriangle({3.0f, -0.5f, 0.0f}, a, b, c), b);
}

TEST(EmbreeDevice, TurnsAFailedCallIntoAnExceptionNamingIt) {
  const EmbreeDevice device;
  EmbreeScene scene(device);
  rtcCommitScene(scene.get());
  EXPECT_NO_THROW(device.ThrowIfError("commit of an empty scene"));
  EXPECT_FALSE(scene.Intersect({0, 0, 0}, {0, 0, 1}, 0.0f, 1.0f).hit());
  // a geometry type Embree does not know
  EXPECT_EQ(rtcNewGeometry(device.get(), static_cast<RTCGeometryType>(999)), nullptr);
  try {
    device.ThrowIfError("rtcNewGeometry");
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("Embree: rtcNewGeometry: error"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(device.ThrowIfError("after the check"));  // reported once
}

}  // namespace
}  // namespace rgbdlab::geometry
