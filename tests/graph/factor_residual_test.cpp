// Every factor's residual at configurations whose value is known in closed form.
#include <cmath>

#include <gtest/gtest.h>

#include "factor_testing.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"
#include "strata/graph/coplanar_factor.h"
#include "strata/graph/floor_room_factor.h"
#include "strata/graph/keyframe_floor_factor.h"
#include "strata/graph/pose_object_factor.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/prior_factor.h"
#include "strata/graph/room_planes_factor.h"
#include "strata/graph/room_walls_factor.h"

namespace strata {
namespace {

using testing::parametersOf;
using testing::residualAt;

const SE3 kTurnZ(SO3::exp(Vector3(0, 0, 0.6)), Vector3::Zero());

}  // namespace

TEST(BetweenFactorSE3, ZeroAtTheMeasurement) {
  const SE3 a(SO3::exp(Vector3(0.2, 0.1, -0.3)), Vector3(1, 2, 3));
  const SE3 z(SO3::exp(Vector3(-0.1, 0.4, 0.2)), Vector3(0.5, -1, 0.2));
  const BetweenFactorSE3 f(X(0), X(1), z, Matrix6::Identity());
  EXPECT_LT(residualAt(f, {parametersOf(a), parametersOf(a * z)}).norm(), 1e-12);
}

TEST(BetweenFactorSE3, MatchesG2oErrorAtKnownOffsets) {
  Matrix6 info = Matrix6::Identity();
  info.topLeftCorner<3, 3>() *= 4.0;
  const BetweenFactorSE3 f(X(0), X(1), SE3::identity(), info);
  // Translation error (1, 0, 0) with weight 4; rotation error vec(q) = (0, 0, sin(0.3)).
  const SE3 shifted(SO3::identity(), Vector3(1, 0, 0));
  EXPECT_NEAR(residualAt(f, {parametersOf(SE3()), parametersOf(shifted)}).squaredNorm(), 4.0, 1e-12);
  const Eigen::VectorXd r = residualAt(f, {parametersOf(SE3()), parametersOf(kTurnZ)});
  EXPECT_NEAR(r.squaredNorm(), std::pow(std::sin(0.3), 2), 1e-12);
  EXPECT_NEAR(r(5), std::sin(0.3), 1e-12);
}

TEST(BetweenFactorSE2, MatchesG2oErrorAtKnownOffsets) {
  const BetweenFactorSE2 f(X(0), X(1), Pose2(1, 0, 0), Matrix3::Identity());
  // X_j = (1, 0.5, 0.2) from the origin: e = (0, 0.5, 0.2).
  const Eigen::VectorXd r = residualAt(f, {parametersOf(Pose2()), parametersOf(Pose2(1, 0.5, 0.2))});
  EXPECT_TRUE(r.isApprox(Eigen::Vector3d(0, 0.5, 0.2), 1e-12));
  // The angle error wraps: 3.0 - (-3.0) is -2 pi + 6.
  const BetweenFactorSE2 g(X(0), X(1), Pose2(0, 0, -3.0), Matrix3::Identity());
  EXPECT_NEAR(residualAt(g, {parametersOf(Pose2()), parametersOf(Pose2(0, 0, 3.0))})(2), 6.0 - 2 * M_PI, 1e-12);
}

TEST(ChordalBetweenFactorSE3, EqualsSeSyncTermAtKnownOffsets) {
  const double kappa = 3.0, tau = 5.0;
  const ChordalBetweenFactorSE3 f(X(0), X(1), SE3::identity(), kappa, tau);
  // |R - I|_F^2 = 8 sin^2(phi/2) for a rotation by phi.
  EXPECT_NEAR(residualAt(f, {parametersOf(SE3()), parametersOf(kTurnZ)}).squaredNorm(),
              kappa * 8 * std::pow(std::sin(0.3), 2), 1e-12);
  const SE3 shifted(SO3::identity(), Vector3(0, 2, 0));
  EXPECT_NEAR(residualAt(f, {parametersOf(SE3()), parametersOf(shifted)}).squaredNorm(), tau * 4, 1e-12);
}

TEST(ChordalBetweenFactorSE3, EqualsFrobeniusFormulaAnywhere) {
  const SE3 a(SO3::exp(Vector3(0.2, 0.1, -0.3)), Vector3(1, 2, 3));
  const SE3 b(SO3::exp(Vector3(-1.2, 0.5, 0.7)), Vector3(-1, 0, 4));
  const SE3 z(SO3::exp(Vector3(0.3, -0.4, 0.2)), Vector3(0.5, -1, 0.2));
  const double kappa = 2.5, tau = 0.7;
  const ChordalBetweenFactorSE3 f(X(0), X(1), z, kappa, tau);
  const Matrix3 Ri = a.rotation().matrix(), Rj = b.rotation().matrix(), Rz = z.rotation().matrix();
  const double expected = kappa * (Rj - Ri * Rz).squaredNorm() +
                          tau * (b.translation() - a.translation() - Ri * z.translation()).squaredNorm();
  EXPECT_NEAR(residualAt(f, {parametersOf(a), parametersOf(b)}).squaredNorm(), expected, 1e-12);
}

TEST(ChordalBetweenFactorSE2, EqualsFrobeniusFormulaAnywhere) {
  const Pose2 a(1, 2, 0.4), b(-1, 0.5, -2.0), z(0.3, -0.2, 0.9);
  const double kappa = 4.0, tau = 1.5;
  const ChordalBetweenFactorSE2 f(X(0), X(1), z, kappa, tau);
  const Matrix2 Ri = a.rotationMatrix();
  const double expected = kappa * (b.rotationMatrix() - Ri * z.rotationMatrix()).squaredNorm() +
                          tau * (b.translation() - a.translation() - Ri * z.translation()).squaredNorm();
  EXPECT_NEAR(residualAt(f, {parametersOf(a), parametersOf(b)}).squaredNorm(), expected, 1e-12);
  EXPECT_THROW(ChordalBetweenFactorSE2(X(0), X(1), z, 0.0, 1.0), InvalidArgument);
}

TEST(PriorFactorSE3, MatchesErrorAtKnownOffset) {
  const PriorFactorSE3 f(X(0), SE3::identity(), 9.0 * Matrix6::Identity());
  const SE3 x(SO3::identity(), Vector3(0, 0, 1));
  EXPECT_NEAR(residualAt(f, {parametersOf(x)}).squaredNorm(), 9.0, 1e-12);
  EXPECT_NEAR(residualAt(f, {parametersOf(kTurnZ)}).squaredNorm(), 9.0 * std::pow(std::sin(0.3), 2), 1e-12);
}

TEST(PriorFactorSE2, MatchesErrorAtKnownOffset) {
  const PriorFactorSE2 f(X(0), Pose2(1, 1, M_PI / 2), Matrix3::Identity());
  // In the prior's frame, world offset (1, 0) is (0, -1).
  const Eigen::VectorXd r = residualAt(f, {parametersOf(Pose2(2, 1, M_PI / 2 + 0.1))});
  EXPECT_TRUE(r.isApprox(Eigen::Vector3d(0, -1, 0.1), 1e-12));
}

TEST(BetweenFactor, RejectsIndefiniteInformation) {
  Matrix6 info = Matrix6::Identity();
  info(0, 0) = -1;
  EXPECT_THROW(BetweenFactorSE3(X(0), X(1), SE3(), info), InvalidArgument);
}

// A plane fitted to no inliers carries no information: the factor refuses it and says why.
TEST(PosePlaneFactor, RejectsAPlaneWithoutInformation) {
  try {
    PosePlaneFactor(X(0), P(0), Plane3(Vector3::UnitX(), 1), Matrix3::Zero());
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("positive definite"), std::string::npos) << e.what();
  }
}

}  // namespace strata

namespace strata {

TEST(PosePlaneFactor, ZeroAtThePredictionAndKnownOffsets) {
  // The floor z = 0 seen from a keyframe 1.2 m above it: in the keyframe frame n = (0, 0, 1), d = 1.2.
  const SE3 pose(SO3::exp(Vector3(0, 0, 0.7)), Vector3(3, -2, 1.2));
  const Plane3 floor(Vector3::UnitZ(), 0.0);
  const Plane3 seen = floor.transformedBy(pose.inverse());
  EXPECT_TRUE(seen.normal().isApprox(Vector3::UnitZ(), 1e-12));
  EXPECT_NEAR(seen.distance(), 1.2, 1e-12);
  std::vector<double> plane(4);
  toParameters(floor, plane.data());
  const PosePlaneFactor exact(X(0), P(0), seen, Matrix3::Identity());
  EXPECT_LT(residualAt(exact, {parametersOf(pose), plane}).norm(), 1e-12);
  // Measured 0.1 m closer: the distance residual is 0.1; tilted by 0.2 rad: a normal residual of sin(0.2).
  const PosePlaneFactor closer(X(0), P(0), Plane3(Vector3::UnitZ(), 1.1), 4.0 * Matrix3::Identity());
  EXPECT_NEAR(residualAt(closer, {parametersOf(pose), plane})(2), 2 * 0.1, 1e-12);
  const Plane3 tilted = seen.retract(Vector3(0.2, 0, 0));
  const PosePlaneFactor tilt(X(0), P(0), tilted, Matrix3::Identity());
  EXPECT_NEAR(residualAt(tilt, {parametersOf(pose), plane}).head<2>().norm(), std::sin(0.2), 1e-9);
}

}  // namespace strata

namespace strata {

TEST(PoseObjectFactor, ZeroAtThePredictionAndKnownOffsets) {
  // A chair at (4, -1, 0.45) seen from a keyframe at (3, -2, 1.2) turned a quarter left: 1 m ahead (the body's x
  // was the world's y), 1 m to the right (-y in the body), 0.75 m below.
  const SE3 pose(SO3::exp(Vector3(0, 0, M_PI / 2)), Vector3(3, -2, 1.2));
  const std::vector<double> chair = {4, -1, 0.45};
  const PoseObjectFactor exact(X(0), O(0), Vector3(1, -1, -0.75), Matrix3::Identity());
  EXPECT_LT(residualAt(exact, {parametersOf(pose), chair}).norm(), 1e-12);
  // Measured 0.2 m farther ahead with a sigma of 0.1 m along x: a residual of 2 there.
  const PoseObjectFactor farther(X(0), O(0), Vector3(1.2, -1, -0.75), Vector3(100, 1, 1).asDiagonal());
  EXPECT_TRUE(residualAt(farther, {parametersOf(pose), chair}).isApprox(Vector3(-2, 0, 0), 1e-9));
  EXPECT_THROW(PoseObjectFactor(X(0), O(0), Vector3::Zero(), -Matrix3::Identity()), InvalidArgument);
}

TEST(KeyframeFloorFactor, ResidualIsTheHeightAboveTheFloorsTravelHeight) {
  const KeyframeFloorFactor f(X(0), F(0), 0.02);
  const SE3 pose(SO3::exp(Vector3(0.1, 0, 1)), Vector3(4, 5, 4.25));
  EXPECT_NEAR(residualAt(f, {parametersOf(pose), {4.2}})(0), 0.05 / 0.02, 1e-9);
  EXPECT_THROW(KeyframeFloorFactor(X(0), F(0), 0.0), InvalidArgument);
}

}  // namespace strata

namespace strata {
namespace {

std::vector<double> planeParameters(const Vector3& n, double d) {
  std::vector<double> x(4);
  toParameters(Plane3(n, d), x.data());
  return x;
}

}  // namespace

// A 4 x 6 room from x = 1..5, y = -1..5 with inward normals: centre (3, 2).
TEST(RoomPlanesFactor, ZeroAtTheCentreOfAParallelRoomAndKnownOffsets) {
  const RoomPlanesFactor f(R(0), {{P(0), P(1)}, {P(2), P(3)}}, 0.1, 0.01);
  ASSERT_EQ(f.residualDimension(), 8);
  const testing::Parameters walls = {planeParameters(Vector3::UnitX(), -1), planeParameters(-Vector3::UnitX(), 5),
                                     planeParameters(Vector3::UnitY(), 1), planeParameters(-Vector3::UnitY(), 5)};
  testing::Parameters values = {{3, 2, 1.2}};
  values.insert(values.end(), walls.begin(), walls.end());
  EXPECT_LT(residualAt(f, values).norm(), 1e-12);
  values[0] = {3.5, 1, 7};  // 0.5 m off along x: s_a - s_b = 1, residual 1 / (2 * 0.1); 1 m off along y: 10
  const Eigen::VectorXd r = residualAt(f, values);
  EXPECT_NEAR(r[0], 5, 1e-12);
  EXPECT_NEAR(r[4], -10, 1e-12);
  EXPECT_LT(r.segment<3>(1).norm() + r.segment<3>(5).norm(), 1e-12);
  // The far wall tilted by 0.01 rad about z: the parallel part is |n_a + n_b| / sigma = 2 sin(0.005) / 0.01.
  values = {{3, 2, 0},
            planeParameters(Vector3::UnitX(), -1),
            planeParameters(Vector3(-std::cos(0.01), std::sin(0.01), 0), 5)};
  const RoomPlanesFactor corridor(R(1), {{P(0), P(1)}}, 0.1, 0.01);
  EXPECT_NEAR(residualAt(corridor, values).segment<3>(1).norm(), 2 * std::sin(0.005) / 0.01, 1e-9);
  // Held along the corridor: u = (-n_y, n_x) of (1, 0, 0) is (0, 1); the centre at y = 2 against along = 1.5.
  const RoomPlanesFactor held(R(1), {P(0), P(1)}, 0.1, 0.01, 1.5, 0.25);
  values[2] = planeParameters(-Vector3::UnitX(), 5);
  ASSERT_EQ(held.residualDimension(), 5);
  EXPECT_NEAR(residualAt(held, values)[4], 2, 1e-12);
  EXPECT_THROW(RoomPlanesFactor(R(1), {P(0), P(1)}, 0.1, 0.01, 1.5, 0), InvalidArgument);
}

TEST(RoomWallsFactor, ZeroWhereTheCentreKeepsItsOffsetsAndKnownOtherwise) {
  // An L room's three walls: x = 0 (facing +x), y = 0 (facing +y), x = 8 (facing -x); the centre at (3, 2) keeps
  // 3, 2 and 5 m from them.
  const RoomWallsFactor f(R(0), {P(0), P(1), P(2)}, {3, 2, 5}, 0.1);
  ASSERT_EQ(f.residualDimension(), 3);
  testing::Parameters values = {{3, 2, 1.2},
                                planeParameters(Vector3::UnitX(), 0),
                                planeParameters(Vector3::UnitY(), 0),
                                planeParameters(-Vector3::UnitX(), 8)};
  EXPECT_LT(residualAt(f, values).norm(), 1e-12);
  values[0] = {3.5, 1.5, 9};  // 0.5 m east: +5 from the west wall, -5 from the east one; 0.5 m south: -5
  const Eigen::VectorXd r = residualAt(f, values);
  EXPECT_NEAR(r[0], 5, 1e-12);
  EXPECT_NEAR(r[1], -5, 1e-12);
  EXPECT_NEAR(r[2], -5, 1e-12);
  EXPECT_EQ(f.walls(), (std::vector<Key>{P(0), P(1), P(2)}));
}

TEST(RoomWallsFactor, RejectsBadWallSetsOffsetsAndSigmas) {
  EXPECT_THROW(RoomWallsFactor(R(0), {}, {}, 0.1), InvalidArgument);
  EXPECT_THROW(RoomWallsFactor(R(0), {P(0), P(0)}, {1, 1}, 0.1), InvalidArgument);
  EXPECT_THROW(RoomWallsFactor(R(0), {P(0)}, {1, 2}, 0.1), InvalidArgument);
  EXPECT_THROW(RoomWallsFactor(R(0), {P(0)}, {NAN}, 0.1), InvalidArgument);
  EXPECT_THROW(RoomWallsFactor(R(0), {P(0)}, {1}, 0), InvalidArgument);
  EXPECT_THROW(
      RoomWallsFactor(R(0), {P(0), P(1), P(2), P(3), P(4), P(5), P(6), P(7)}, std::vector<double>(8, 1.0), 0.1),
      InvalidArgument);
}

TEST(RoomPlanesFactor, RejectsBadWallSetsAndSigmas) {
  EXPECT_THROW(RoomPlanesFactor(R(0), {}, 0.1, 0.1), InvalidArgument);
  EXPECT_THROW(RoomPlanesFactor(R(0), {{P(0), P(0)}}, 0.1, 0.1), InvalidArgument);
  EXPECT_THROW(RoomPlanesFactor(R(0), {{P(0), P(1)}, {P(1), P(2)}}, 0.1, 0.1), InvalidArgument);
  EXPECT_THROW(RoomPlanesFactor(R(0), {{P(0), P(1)}, {P(2), P(3)}, {P(4), P(5)}}, 0.1, 0.1), InvalidArgument);
  EXPECT_THROW(RoomPlanesFactor(R(0), {{P(0), P(1)}}, 0, 0.1), InvalidArgument);
  EXPECT_THROW(RoomPlanesFactor(R(0), {{P(0), P(1)}}, 0.1, std::nan("")), InvalidArgument);
}

TEST(FloorRoomFactor, ResidualIsTheRoomsHeightAboveItsFloor) {
  const FloorRoomFactor f(F(0), R(0), 0.05);
  EXPECT_NEAR(residualAt(f, {{1.3}, {4, 5, 1.4}})[0], 2, 1e-12);
  EXPECT_THROW(FloorRoomFactor(F(0), R(0), -1), InvalidArgument);
}

}  // namespace strata

namespace strata {

TEST(CoplanarFactor, ZeroForTheSamePlaneAndKnownOffsets) {
  const CoplanarFactor f(P(0), P(1), 0.01, 0.05);
  std::vector<double> a(4), b(4);
  toParameters(Plane3(Vector3(0.6, 0.8, 0), -3), a.data());
  EXPECT_LT(residualAt(f, {a, a}).norm(), 1e-12);
  toParameters(Plane3(Vector3(0.6, 0.8, 0), -3.1), b.data());  // 0.1 m apart: 2 sigmas
  const Eigen::VectorXd r = residualAt(f, {a, b});
  EXPECT_NEAR(r[3], 2, 1e-12);
  EXPECT_LT(r.head<3>().norm(), 1e-12);
  EXPECT_THROW(CoplanarFactor(P(0), P(0), 0.01, 0.05), InvalidArgument);
  EXPECT_THROW(CoplanarFactor(P(0), P(1), 0, 0.05), InvalidArgument);
}

}  // namespace strata
