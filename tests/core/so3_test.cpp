#include "strata/core/so3.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {

TEST(SO3, ExpOfQuarterTurnAboutZ) {
  const SO3 R = SO3::exp(Vector3(0, 0, M_PI / 2));
  EXPECT_TRUE((R * Vector3(1, 0, 0)).isApprox(Vector3(0, 1, 0), 1e-12));
  Matrix3 expected;
  expected << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  EXPECT_TRUE(R.matrix().isApprox(expected, 1e-12));
}

TEST(SO3, LogInvertsExp) {
  Rng rng(3);
  for (int k = 0; k < 200; ++k) {
    Vector3 phi = rng.normal3(1.0);
    if (phi.norm() > 3.1) phi *= 3.1 / phi.norm();
    EXPECT_TRUE(SO3::exp(phi).log().isApprox(phi, 1e-10)) << phi.transpose();
  }
  const Vector3 tiny(1e-9, -2e-9, 3e-9);
  EXPECT_TRUE(SO3::exp(tiny).log().isApprox(tiny, 1e-12));
  EXPECT_NEAR(SO3::exp(Vector3(0, M_PI, 0)).log().norm(), M_PI, 1e-12);
}

TEST(SO3, ComposeInverseBetween) {
  const SO3 a = SO3::exp(Vector3(0.1, -0.4, 0.3)), b = SO3::exp(Vector3(-0.7, 0.2, 0.05));
  EXPECT_TRUE((a * b).matrix().isApprox(a.matrix() * b.matrix(), 1e-12));
  EXPECT_TRUE((a * a.inverse()).isApprox(SO3::identity()));
  EXPECT_TRUE((a * a.between(b)).isApprox(b));
}

TEST(SO3, AdjointMovesPerturbationsAcross) {
  const SO3 R = SO3::exp(Vector3(0.3, 0.2, -0.5));
  const Vector3 v(0.01, -0.02, 0.03);
  EXPECT_TRUE((R * SO3::exp(v)).isApprox(SO3::exp(R.adjoint() * v) * R, 1e-12));
}

TEST(SO3, RightJacobianMatchesNumericalDerivative) {
  const double h = 1e-6;
  for (const Vector3& phi : {Vector3(0.3, -0.2, 0.9), Vector3(1e-7, 2e-7, 0), Vector3(2.0, 1.0, -0.5)}) {
    const Matrix3 Jr = SO3::rightJacobian(phi);
    Matrix3 numeric;
    for (int c = 0; c < 3; ++c) {
      const Vector3 d = h * Vector3::Unit(c);
      const Vector3 plus = (SO3::exp(phi).inverse() * SO3::exp(phi + d)).log();
      const Vector3 minus = (SO3::exp(phi).inverse() * SO3::exp(phi - d)).log();
      numeric.col(c) = (plus - minus) / (2 * h);
    }
    EXPECT_TRUE(Jr.isApprox(numeric, 1e-7)) << phi.transpose();
    EXPECT_TRUE((SO3::rightJacobianInverse(phi) * Jr).isApprox(Matrix3::Identity(), 1e-10));
  }
}

TEST(SO3, FromMatrixProjectsOntoRotations) {
  const SO3 R = SO3::exp(Vector3(0.4, 0.1, -0.2));
  Matrix3 noisy = R.matrix();
  noisy(0, 1) += 1e-3;
  EXPECT_TRUE(SO3::fromMatrix(noisy).isApprox(R, 1e-3));
  EXPECT_NEAR(SO3::fromMatrix(2.0 * R.matrix()).matrix().determinant(), 1.0, 1e-12);
  // A reflection is mapped to a proper rotation.
  EXPECT_NEAR(SO3::fromMatrix(-Matrix3::Identity()).matrix().determinant(), 1.0, 1e-12);
}

TEST(SO3, RejectsZeroQuaternion) {
  EXPECT_THROW(SO3::fromQuaternion(Quaternion(0, 0, 0, 0)), InvalidArgument);
  EXPECT_THROW(SO3::fromQuaternion(Quaternion(NAN, 0, 0, 1)), InvalidArgument);
  EXPECT_NEAR(SO3::fromQuaternion(Quaternion(2, 0, 0, 0)).quaternion().w(), 1.0, 1e-15);
}

}  // namespace strata
