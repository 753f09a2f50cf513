#include "strata/graph/information.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

namespace strata {

TEST(Information, NearestPositiveDefiniteLeavesDefiniteMatricesAlone) {
  Matrix3 M;
  M << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  EXPECT_TRUE(isPositiveDefinite(M));
  EXPECT_TRUE(nearestPositiveDefinite(M).isApprox(M, 1e-12));
}

TEST(Information, NearestPositiveDefiniteClipsNegativeEigenvalues) {
  Matrix3 M = Matrix3::Zero();
  M.diagonal() << 10, -2, 0;
  EXPECT_FALSE(isPositiveDefinite(M));
  const MatrixX P = nearestPositiveDefinite(M);
  EXPECT_TRUE(isPositiveDefinite(P));
  EXPECT_NEAR(P(0, 0), 10, 1e-12);
  EXPECT_NEAR(P(1, 1), 10 * kRelativeEigenvalueFloor, 1e-15);
  EXPECT_NEAR(P(2, 2), 10 * kRelativeEigenvalueFloor, 1e-15);
}

TEST(Information, SqrtInformationIsUpperTriangularFactor) {
  Matrix3 M;
  M << 4, 1, 0, 1, 3, 0.5, 0, 0.5, 2;
  const MatrixX U = sqrtInformation(M);
  EXPECT_TRUE((U.transpose() * U).isApprox(M, 1e-12));
  EXPECT_NEAR(U(1, 0), 0, 0);
}

TEST(Information, SeSyncWeightsFollowSeSyncsReader) {
  // Isotropic 3-D: kappa = omega_R / 2, tau = omega_t (the asymmetry the data README points out).
  Matrix6 info = Matrix6::Zero();
  info.topLeftCorner<3, 3>() = 10 * Matrix3::Identity();
  info.bottomRightCorner<3, 3>() = 400 * Matrix3::Identity();
  EXPECT_NEAR(seSyncWeights(info).kappa, 200, 1e-12);
  EXPECT_NEAR(seSyncWeights(info).tau, 10, 1e-12);
  // 2-D: kappa = I33 and tau = 2 / tr(Omega_tt^-1); the cross terms are ignored.
  Matrix3 info2;
  info2 << 2, 0, 5, 0, 4, 5, 5, 5, 30;
  EXPECT_NEAR(seSyncWeights(info2).kappa, 30, 1e-12);
  EXPECT_NEAR(seSyncWeights(info2).tau, 2.0 / (0.5 + 0.25), 1e-12);
}

}  // namespace strata
