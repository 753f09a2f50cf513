// Every factor's Jacobians against numerical differentiation, at random configurations.
#include <gtest/gtest.h>

#include "factor_testing.h"
#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"
#include "strata/graph/coplanar_factor.h"
#include "strata/graph/floor_room_factor.h"
#include "strata/graph/keyframe_floor_factor.h"
#include "strata/graph/pose_object_factor.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/prior_factor.h"
#include "strata/graph/reprojection_factor.h"
#include "strata/graph/room_planes_factor.h"
#include "strata/graph/room_walls_factor.h"

namespace strata {
namespace {

using testing::jacobianError;
using testing::parametersOf;

SE3 randomPose(Rng& rng, double spread = 2.0) { return SE3(SO3::exp(rng.normal3(0.8)), rng.normal3(spread)); }
Pose2 randomPose2(Rng& rng) { return Pose2(rng.normal(0, 2), rng.normal(0, 2), rng.uniform(-2.5, 2.5)); }

Matrix6 randomInformation6(Rng& rng) {
  Matrix6 A;
  for (int i = 0; i < 36; ++i) A.data()[i] = rng.normal();
  return A * A.transpose() + Matrix6::Identity();
}

Matrix3 randomInformation3(Rng& rng) {
  Matrix3 A;
  for (int i = 0; i < 9; ++i) A.data()[i] = rng.normal();
  return A * A.transpose() + Matrix3::Identity();
}

}  // namespace

TEST(BetweenFactorSE3, JacobiansMatchNumericalDifferentiation) {
  Rng rng(11);
  for (int k = 0; k < 20; ++k) {
    const SE3 a = randomPose(rng), b = randomPose(rng);
    // Measurements near the truth and far from it, so that E is both small and large.
    const SE3 z = k % 2 ? a.between(b) * SE3(SO3::exp(rng.normal3(0.05)), rng.normal3(0.1)) : randomPose(rng);
    const BetweenFactorSE3 f(X(0), X(1), z, randomInformation6(rng));
    EXPECT_LT(jacobianError(f, {parametersOf(a), parametersOf(b)}), 1e-6);
  }
}

TEST(BetweenFactorSE2, JacobiansMatchNumericalDifferentiation) {
  Rng rng(12);
  for (int k = 0; k < 20; ++k) {
    const Pose2 a = randomPose2(rng), b = randomPose2(rng);
    const Pose2 z = a.between(b) * Pose2(rng.normal(0, 0.1), rng.normal(0, 0.1), rng.normal(0, 0.1));
    const BetweenFactorSE2 f(X(0), X(1), z, randomInformation3(rng));
    EXPECT_LT(jacobianError(f, {parametersOf(a), parametersOf(b)}), 1e-6);
  }
}

TEST(ChordalBetweenFactorSE3, JacobiansMatchNumericalDifferentiation) {
  Rng rng(13);
  for (int k = 0; k < 20; ++k) {
    const ChordalBetweenFactorSE3 f(X(0), X(1), randomPose(rng), rng.uniform(0.5, 50), rng.uniform(0.5, 50));
    EXPECT_LT(jacobianError(f, {parametersOf(randomPose(rng)), parametersOf(randomPose(rng))}), 1e-6);
  }
}

TEST(ChordalBetweenFactorSE2, JacobiansMatchNumericalDifferentiation) {
  Rng rng(14);
  for (int k = 0; k < 20; ++k) {
    const ChordalBetweenFactorSE2 f(X(0), X(1), randomPose2(rng), rng.uniform(0.5, 50), rng.uniform(0.5, 50));
    EXPECT_LT(jacobianError(f, {parametersOf(randomPose2(rng)), parametersOf(randomPose2(rng))}), 1e-6);
  }
}

TEST(PriorFactorSE3, JacobiansMatchNumericalDifferentiation) {
  Rng rng(15);
  for (int k = 0; k < 20; ++k) {
    const PriorFactorSE3 f(X(0), randomPose(rng), randomInformation6(rng));
    EXPECT_LT(jacobianError(f, {parametersOf(randomPose(rng))}), 1e-6);
  }
}

TEST(PriorFactorSE2, JacobiansMatchNumericalDifferentiation) {
  Rng rng(16);
  for (int k = 0; k < 20; ++k) {
    const Pose2 prior = randomPose2(rng);
    const Pose2 x = prior * Pose2(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 0.5));
    const PriorFactorSE2 f(X(0), prior, randomInformation3(rng));
    EXPECT_LT(jacobianError(f, {parametersOf(x)}), 1e-6);
  }
}

}  // namespace strata

namespace strata {

TEST(PosePlaneFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(17);
  for (int k = 0; k < 20; ++k) {
    const SE3 pose(SO3::exp(rng.normal3(0.8)), rng.normal3(3.0));
    const Plane3 world(rng.normal3(1.0), rng.normal(0, 4));
    // Measured near the prediction, so that the normal residual is small but not zero.
    const Plane3 measured = world.transformedBy(pose.inverse()).retract(rng.normal3(0.05));
    Matrix3 A;
    for (int i = 0; i < 9; ++i) A.data()[i] = rng.normal();
    const PosePlaneFactor f(X(0), P(0), measured, A * A.transpose() + Matrix3::Identity());
    std::vector<double> plane(4);
    toParameters(world, plane.data());
    EXPECT_LT(testing::jacobianError(f, {testing::parametersOf(pose), plane}), 1e-6);
  }
}

}  // namespace strata

namespace strata {

TEST(KeyframeFloorFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(18);
  for (int k = 0; k < 10; ++k) {
    const SE3 pose(SO3::exp(rng.normal3(0.5)), rng.normal3(3.0));
    const KeyframeFloorFactor f(X(0), F(0), rng.uniform(0.01, 0.5));
    EXPECT_LT(testing::jacobianError(f, {testing::parametersOf(pose), {rng.normal(0, 2)}}), 1e-6);
  }
}

}  // namespace strata

namespace strata {

TEST(RoomPlanesFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(19);
  for (int k = 0; k < 10; ++k) {
    const int pairs = 1 + k % 2;
    std::vector<std::pair<Key, Key>> walls;
    testing::Parameters values = {{rng.normal(0, 5), rng.normal(0, 5), rng.normal(0, 2)}};
    for (int p = 0; p < pairs; ++p) {
      walls.emplace_back(P(2 * p), P(2 * p + 1));
      for (int s = 0; s < 2; ++s) {
        std::vector<double> x(4);
        toParameters(Plane3(rng.normal3(1.0), rng.normal(0, 4)), x.data());
        values.push_back(x);
      }
    }
    const RoomPlanesFactor f(R(0), walls, rng.uniform(0.02, 0.3), rng.uniform(0.005, 0.1));
    EXPECT_LT(testing::jacobianError(f, values), 1e-5);
    if (pairs == 1) {
      const RoomPlanesFactor corridor(R(0), walls[0], 0.1, 0.02, rng.normal(0, 3), rng.uniform(0.2, 2));
      EXPECT_LT(testing::jacobianError(corridor, values), 1e-5);
    }
  }
}

TEST(RoomWallsFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(23);
  for (int k = 0; k < 10; ++k) {
    const int n = 1 + k % 6;
    std::vector<Key> walls;
    std::vector<double> offsets;
    testing::Parameters values = {{rng.normal(0, 5), rng.normal(0, 5), rng.normal(0, 2)}};
    for (int i = 0; i < n; ++i) {
      walls.push_back(P(i));
      offsets.push_back(rng.normal(0, 3));
      std::vector<double> x(4);
      toParameters(Plane3(rng.normal3(1.0), rng.normal(0, 4)), x.data());
      values.push_back(x);
    }
    const RoomWallsFactor f(R(0), walls, offsets, rng.uniform(0.02, 0.3));
    EXPECT_LT(testing::jacobianError(f, values), 1e-5);
  }
}

TEST(FloorRoomFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(20);
  const FloorRoomFactor f(F(0), R(0), 0.07);
  EXPECT_LT(testing::jacobianError(f, {{rng.normal(0, 2)}, {rng.normal(0, 3), rng.normal(0, 3), rng.normal(0, 3)}}),
            1e-6);
}

}  // namespace strata

namespace strata {

TEST(CoplanarFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(21);
  for (int k = 0; k < 10; ++k) {
    testing::Parameters values(2, std::vector<double>(4));
    toParameters(Plane3(rng.normal3(1.0), rng.normal(0, 5)), values[0].data());
    toParameters(Plane3(rng.normal3(1.0), rng.normal(0, 5)), values[1].data());
    const CoplanarFactor f(P(0), P(1), rng.uniform(0.005, 0.1), rng.uniform(0.01, 0.3));
    EXPECT_LT(testing::jacobianError(f, values), 1e-6);
  }
}

}  // namespace strata

namespace strata {

TEST(PoseObjectFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(22);
  for (int k = 0; k < 20; ++k) {
    const SE3 pose(SO3::exp(rng.normal3(0.8)), rng.normal3(3.0));
    const Vector3 object = rng.normal3(4.0);
    Matrix3 A;
    for (int i = 0; i < 9; ++i) A.data()[i] = rng.normal();
    const PoseObjectFactor f(X(0), O(0), pose.inverse() * object + rng.normal3(0.3),
                             A * A.transpose() + Matrix3::Identity());
    EXPECT_LT(testing::jacobianError(f, {testing::parametersOf(pose), {object.x(), object.y(), object.z()}}), 1e-6);
  }
}

TEST(ReprojectionFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(21);
  const PinholeCamera camera{520, 510, 320, 240};
  // The camera looking along the body's x axis (z forward, x right, y down), a little off the body's origin.
  const SE3 T_body_camera(SO3::fromMatrix((Matrix3() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished()), Vector3(0.2, 0, 0.5));
  for (int k = 0; k < 20; ++k) {
    const SE3 pose(SO3::exp(rng.normal3(0.5)), rng.normal3(2.0));
    // A point in front of the camera, anywhere in its view.
    const Vector3 in_camera(rng.uniform(-2, 2), rng.uniform(-1.5, 1.5), rng.uniform(2, 8));
    const Vector3 point = pose * T_body_camera * in_camera;
    const ReprojectionFactor f(X(0), L(0), camera.project(in_camera) + Vector2(rng.normal(0, 3), rng.normal(0, 3)),
                               camera, T_body_camera, rng.uniform(0.5, 2), rng.uniform(0.1, 1));
    EXPECT_LT(testing::jacobianError(f, {testing::parametersOf(pose), {point.x(), point.y(), point.z()}}), 1e-6);
  }
}

TEST(ReprojectionFactor, KnownResidualsAndBehindTheCamera) {
  const PinholeCamera camera{500, 500, 320, 240};
  const SE3 pose(SO3::exp(Vector3(0, 0, 0.3)), Vector3(1, 2, 0));
  // Camera = body: a point 4 m ahead and 0.4 m right lands 50 px right of the centre.
  const Vector3 point = pose * Vector3(0.4, 0, 4);
  const ReprojectionFactor exact(X(0), L(0), Vector2(370, 240), camera, SE3(), 1.0);
  EXPECT_LT(testing::residualAt(exact, {testing::parametersOf(pose), {point.x(), point.y(), point.z()}}).norm(), 1e-9);
  // Measured 3 px lower with sigma 0.5 and weight 0.25: residual (0, -3) * sqrt(0.25) / 0.5 = (0, -3).
  const ReprojectionFactor off(X(0), L(0), Vector2(370, 243), camera, SE3(), 0.5, 0.25);
  const Eigen::VectorXd r = testing::residualAt(off, {testing::parametersOf(pose), {point.x(), point.y(), point.z()}});
  EXPECT_NEAR(r(0), 0, 1e-9);
  EXPECT_NEAR(r(1), -3, 1e-9);
  EXPECT_NEAR(off.pixels(r.squaredNorm()), 3, 1e-9);
  const ReprojectionFactor loose(X(0), L(0), Vector2(370, 243), camera, SE3(), 1.5, 1.0);  // residual -2: still 3 px
  EXPECT_NEAR(
      loose.pixels(
          testing::residualAt(loose, {testing::parametersOf(pose), {point.x(), point.y(), point.z()}}).squaredNorm()),
      3, 1e-9);
  const Vector3 behind = pose * Vector3(0, 0, -2);
  const std::vector<double> pose_parameters = testing::parametersOf(pose),
                            behind_point{behind.x(), behind.y(), behind.z()};
  const double* values[] = {pose_parameters.data(), behind_point.data()};
  double residuals[2];
  EXPECT_FALSE(exact.evaluate(values, residuals, nullptr));
  EXPECT_THROW(ReprojectionFactor(X(0), L(0), Vector2(0, 0), camera, SE3(), 0.0), InvalidArgument);
  EXPECT_THROW(ReprojectionFactor(X(0), L(0), Vector2(0, 0), camera, SE3(), 1.0, 0.0), InvalidArgument);
}

TEST(ReprojectionFactor, ARevisedWeightScalesTheResidualNotThePixels) {
  const PinholeCamera camera{500, 500, 320, 240};
  const SE3 pose(SO3::exp(Vector3(0.1, -0.2, 0.3)), Vector3(1, 2, 0));
  const Vector3 point = pose * Vector3(0.4, 0, 4);  // at pixel (370, 240)
  const std::vector<std::vector<double>> at{testing::parametersOf(pose), {point.x(), point.y(), point.z()}};
  ReprojectionFactor original(X(0), L(0), Vector2(366, 243), camera, SE3(), 0.5);  // 5 px off, residual 10
  original.setLoss(RobustLoss::huber(2.0));
  EXPECT_NEAR(testing::residualAt(original, at).norm(), 10, 1e-9);
  const auto f = original.withWeight(0.04);
  EXPECT_DOUBLE_EQ(f->weight(), 0.04);
  EXPECT_DOUBLE_EQ(original.weight(), 1.0);  // factors do not change
  EXPECT_EQ(f->loss().kind, RobustLoss::Kind::Huber);
  EXPECT_EQ(f->loss().scale, 2.0);
  const Eigen::VectorXd r = testing::residualAt(*f, at);
  EXPECT_NEAR(r.norm(), 2, 1e-9);
  EXPECT_NEAR(f->pixels(r.squaredNorm()), 5, 1e-9);
  EXPECT_LT(testing::jacobianError(*f, at), 1e-6);
  EXPECT_THROW(original.withWeight(-1), InvalidArgument);
  EXPECT_THROW(original.withWeight(0), InvalidArgument);
}

}  // namespace strata
