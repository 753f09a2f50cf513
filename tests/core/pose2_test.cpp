#include "strata/core/pose2.h"

#include <cmath>

#include <gtest/gtest.h>

namespace strata {

TEST(Pose2, WrapsAngles) {
  EXPECT_NEAR(wrapAngle(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(wrapAngle(-M_PI), M_PI, 1e-15);
  EXPECT_NEAR(Pose2(0, 0, 7.0).theta(), 7.0 - 2 * M_PI, 1e-15);
}

TEST(Pose2, ComposeAndInverse) {
  const Pose2 a(1, 2, M_PI / 2), b(3, 0, 0.1);
  const Pose2 ab = a * b;
  EXPECT_NEAR(ab.x(), 1, 1e-12);
  EXPECT_NEAR(ab.y(), 5, 1e-12);
  EXPECT_NEAR(ab.theta(), M_PI / 2 + 0.1, 1e-12);
  EXPECT_TRUE((a * a.inverse()).isApprox(Pose2::identity()));
  EXPECT_TRUE((a * a.between(b)).isApprox(b));
  EXPECT_TRUE((a * b).matrix().isApprox(a.matrix() * b.matrix(), 1e-12));
}

TEST(Pose2, LogInvertsExp) {
  for (const Vector3& xi : {Vector3(1, 2, 0.5), Vector3(-3, 1, -2.5), Vector3(1, 1, 1e-9), Vector3(0.2, 0, 0)}) {
    EXPECT_TRUE(Pose2::exp(xi).log().isApprox(xi, 1e-10)) << xi.transpose();
  }
}

TEST(Pose2, AdjointMovesPerturbationsAcross) {
  const Pose2 T(1, -2, 0.7);
  const Vector3 xi(0.01, 0.02, -0.015);
  EXPECT_TRUE((T * Pose2::exp(xi)).isApprox(Pose2::exp(T.adjoint() * xi) * T, 1e-12));
}

TEST(Pose2, RightJacobianMatchesNumericalDerivative) {
  const double h = 1e-6;
  for (const Vector3& xi : {Vector3(0.5, -1.0, 0.8), Vector3(2.0, 1.0, 1e-8), Vector3(-1, 3, -2.0)}) {
    Matrix3 numeric;
    for (int c = 0; c < 3; ++c) {
      const Vector3 d = h * Vector3::Unit(c);
      const Vector3 plus = (Pose2::exp(xi).inverse() * Pose2::exp(xi + d)).log();
      const Vector3 minus = (Pose2::exp(xi).inverse() * Pose2::exp(xi - d)).log();
      numeric.col(c) = (plus - minus) / (2 * h);
    }
    EXPECT_TRUE(Pose2::rightJacobian(xi).isApprox(numeric, 1e-6)) << Pose2::rightJacobian(xi) << "\n\n" << numeric;
  }
}

}  // namespace strata
