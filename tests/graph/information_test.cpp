#include "strata/graph/information.h"

#include "factor_testing.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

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

namespace strata {

TEST(BetweenInformationFromTangent, WeighsASmallPerturbationAsItsTangentInformation) {
  // X_i^-1 X_j = Z Exp(delta): the factor's squared residual must be delta^T Omega delta to first order.
  Matrix6 A;
  for (int i = 0; i < 36; ++i) A.data()[i] = std::sin(1.0 + i);
  const Matrix6 tangent_information = A * A.transpose() + Matrix6::Identity();
  const SE3 xi(SO3::exp(Vector3(0.3, -0.2, 0.5)), Vector3(1, 2, 3));
  const SE3 xj(SO3::exp(Vector3(-0.1, 0.4, 0.2)), Vector3(2, 1, 3.5));
  Vector6 delta;
  delta << 1e-4, -2e-4, 1.5e-4, 2e-4, 1e-4, -3e-4;
  const SE3 measured = xi.between(xj) * SE3::exp(-delta);
  const BetweenFactorSE3 f(X(0), X(1), measured, betweenInformationFromTangent(tangent_information));
  const Eigen::VectorXd r = testing::residualAt(f, {testing::parametersOf(xi), testing::parametersOf(xj)});
  EXPECT_NEAR(r.squaredNorm(), delta.dot(tangent_information * delta), 1e-3 * delta.dot(tangent_information * delta));
  // And back: the factor's information gives the tangent covariance, the inverse of the tangent information.
  const Matrix6 covariance = tangentCovarianceFromBetween(betweenInformationFromTangent(tangent_information));
  EXPECT_LT((covariance * tangent_information - Matrix6::Identity()).norm(), 1e-9);
}

}  // namespace strata

namespace strata {

TEST(MarginalCovariance, OfAPoseHeldByOneRelativeMeasurementIsItsCovariance) {
  // X1 tied to a fixed X0 by one measurement: at the optimum its marginal covariance is the measurement's.
  Matrix6 A;
  for (int i = 0; i < 36; ++i) A.data()[i] = std::cos(2.0 + i);
  const Matrix6 tangent_information = 100 * (A * A.transpose() + Matrix6::Identity());
  FactorGraph graph;
  const SE3 x0(SO3::exp(Vector3(0.1, 0.2, -0.3)), Vector3(1, 0, 2));
  const SE3 z(SO3::exp(Vector3(0.0, 0.3, 0.4)), Vector3(2, -1, 0.5));
  graph.addPose3(X(0), x0);
  graph.setConstant(X(0));
  graph.addPose3(X(1), x0 * z * SE3::exp((Vector6() << 0.05, 0, 0, 0, 0.02, 0).finished()));
  graph.emplace<BetweenFactorSE3>(X(0), X(1), z, betweenInformationFromTangent(tangent_information));
  Optimizer optimizer(graph);
  EXPECT_FALSE(optimizer.marginalCovariance(X(1)));  // not in the problem before optimize()
  optimizer.optimize();
  const auto covariance = optimizer.marginalCovariance(X(1));
  ASSERT_TRUE(covariance);
  EXPECT_LT((*covariance - MatrixX(tangent_information.inverse())).norm(), 1e-6 * tangent_information.inverse().norm());
  EXPECT_FALSE(optimizer.marginalCovariance(X(0)));  // constant
}

}  // namespace strata
