#include "strata/core/se3.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/random.h"

namespace strata {

TEST(SE3, ExpOfPureTranslationAndRotation) {
  Vector6 xi;
  xi << 1, 2, 3, 0, 0, 0;
  EXPECT_TRUE(SE3::exp(xi).translation().isApprox(Vector3(1, 2, 3)));
  // A quarter turn about z with rho = (1, 0, 0) moves along the arc: t = Jl(phi) rho = (2/pi, 2/pi, 0).
  xi << 1, 0, 0, 0, 0, M_PI / 2;
  EXPECT_TRUE(SE3::exp(xi).translation().isApprox(Vector3(2 / M_PI, 2 / M_PI, 0), 1e-12));
}

TEST(SE3, LogInvertsExp) {
  Rng rng(5);
  for (int k = 0; k < 100; ++k) {
    Vector6 xi;
    xi << rng.normal3(2.0), rng.normal3(0.8);
    EXPECT_TRUE(SE3::exp(xi).log().isApprox(xi, 1e-9));
  }
}

TEST(SE3, ComposeInverseBetweenAndPoints) {
  const SE3 a(SO3::exp(Vector3(0.1, 0.2, 0.3)), Vector3(1, -2, 0.5));
  const SE3 b(SO3::exp(Vector3(-0.3, 0.1, 0.7)), Vector3(0, 4, -1));
  const Vector3 p(0.3, -0.7, 2.0);
  EXPECT_TRUE(((a * b) * p).isApprox(a * (b * p), 1e-12));
  EXPECT_TRUE((a * a.inverse()).isApprox(SE3::identity()));
  EXPECT_TRUE((a * a.between(b)).isApprox(b));
  EXPECT_TRUE((a * b).matrix().isApprox(a.matrix() * b.matrix(), 1e-12));
}

TEST(SE3, AdjointMovesPerturbationsAcross) {
  const SE3 T(SO3::exp(Vector3(0.3, -0.1, 0.2)), Vector3(1, 2, 3));
  Vector6 xi;
  xi << 0.01, -0.02, 0.005, 0.003, -0.01, 0.02;
  EXPECT_TRUE((T * SE3::exp(xi)).isApprox(SE3::exp(T.adjoint() * xi) * T, 1e-12));
}

TEST(SE3, RightJacobianMatchesNumericalDerivative) {
  const double h = 1e-6;
  Vector6 a, b;
  a << 0.5, -1.0, 2.0, 0.3, -0.6, 0.9;
  b << 0.5, -1.0, 2.0, 1e-7, 0, -2e-7;
  for (const Vector6& xi : {a, b}) {
    Matrix6 numeric;
    for (int c = 0; c < 6; ++c) {
      const Vector6 d = h * Vector6::Unit(c);
      const Vector6 plus = (SE3::exp(xi).inverse() * SE3::exp(xi + d)).log();
      const Vector6 minus = (SE3::exp(xi).inverse() * SE3::exp(xi - d)).log();
      numeric.col(c) = (plus - minus) / (2 * h);
    }
    EXPECT_TRUE(SE3::rightJacobian(xi).isApprox(numeric, 1e-6)) << SE3::rightJacobian(xi) << "\n\n" << numeric;
  }
}

}  // namespace strata
