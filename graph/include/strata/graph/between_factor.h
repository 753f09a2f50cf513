// Relative-pose constraints with g2o's error definitions, so that the objective is g2o's chi2 = sum e^T Omega e.
//
// Measurement Z_ij = (R~, t~) of X_i^-1 X_j, information Omega in the order [translation, rotation].
//   SE2: e = [ R(th~)^T (R_i^T (t_j - t_i) - t~) ;  wrap(th_j - th_i - th~) ]
//   SE3: e = [ R~^T (R_i^T (t_j - t_i) - t~) ;  vec(q(E)) ],  E = R~^T R_i^T R_j, q(E) with w >= 0.
// Residual r = U e with U^T U = Omega (upper-triangular Cholesky factor).
#pragma once

#include "strata/core/pose2.h"
#include "strata/core/se3.h"
#include "strata/graph/factor.h"

namespace strata {

class BetweenFactorSE2 final : public Factor {
 public:
  // Throws InvalidArgument when information is not positive definite.
  BetweenFactorSE2(Key from, Key to, const Pose2& measured, const Matrix3& information);
  int residualDimension() const override { return 3; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const Pose2& measured() const { return measured_; }
  const Matrix3& information() const { return information_; }

 private:
  Pose2 measured_;
  Matrix3 information_;
  Matrix2 measured_rotation_transpose_;
  Matrix3 sqrt_information_;
};

class BetweenFactorSE3 final : public Factor {
 public:
  // Throws InvalidArgument when information is not positive definite.
  BetweenFactorSE3(Key from, Key to, const SE3& measured, const Matrix6& information);
  int residualDimension() const override { return 6; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const SE3& measured() const { return measured_; }
  const Matrix6& information() const { return information_; }

 private:
  SE3 measured_;
  Matrix6 information_;
  Matrix3 measured_rotation_transpose_;
  Quaternion measured_inverse_;
  Matrix6 sqrt_information_;
};

}  // namespace strata
