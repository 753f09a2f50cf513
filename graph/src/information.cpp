#include "strata/graph/information.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "strata/core/errors.h"

namespace strata {

bool isPositiveDefinite(const MatrixX& M) {
  if (!M.allFinite()) return false;
  const MatrixX S = 0.5 * (M + M.transpose());
  Eigen::LLT<MatrixX> llt(S);
  return llt.info() == Eigen::Success;
}

MatrixX nearestPositiveDefinite(const MatrixX& M) {
  const MatrixX S = 0.5 * (M + M.transpose());
  Eigen::SelfAdjointEigenSolver<MatrixX> eig(S);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  const double largest = lambda.cwiseAbs().maxCoeff();
  const double floor = std::max(kRelativeEigenvalueFloor * largest, kAbsoluteEigenvalueFloor);
  const Eigen::VectorXd clipped = lambda.cwiseMax(floor);
  return eig.eigenvectors() * clipped.asDiagonal() * eig.eigenvectors().transpose();
}

MatrixX sqrtInformation(const MatrixX& M) {
  Eigen::LLT<MatrixX> llt(0.5 * (M + M.transpose()));
  if (llt.info() != Eigen::Success) throw InvalidArgument("information matrix is not positive definite");
  return llt.matrixU();
}

SeSyncWeights seSyncWeights(const Matrix3& information_2d) {
  const Matrix2 tt = information_2d.topLeftCorner<2, 2>();
  return {information_2d(2, 2), 2.0 / tt.inverse().trace()};
}

SeSyncWeights seSyncWeights(const Matrix6& information_3d) {
  const Matrix3 tt = information_3d.topLeftCorner<3, 3>();
  const Matrix3 rr = information_3d.bottomRightCorner<3, 3>();
  return {3.0 / (2.0 * rr.inverse().trace()), 3.0 / tt.inverse().trace()};
}

namespace {

// The factor's rotation error vec(q) is about phi / 2: its rows and columns scale by 2 against the tangent's.
Matrix6 scaleRotation(const Matrix6& M) {
  Vector6 scale;
  scale << 1, 1, 1, 2, 2, 2;
  return scale.asDiagonal() * M * scale.asDiagonal();
}

}  // namespace

Matrix6 betweenInformationFromTangent(const Matrix6& tangent_information) { return scaleRotation(tangent_information); }

Matrix6 tangentCovarianceFromBetween(const Matrix6& between_information) {
  return scaleRotation(between_information.inverse());
}

}  // namespace strata
