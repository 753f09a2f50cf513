// Absolute-pose constraints, with the same error as a between factor from the identity (g2o's prior edges):
//   SE2: e = [ R_z^T (t - t_z) ; wrap(th - th_z) ]
//   SE3: e = [ R_z^T (t - t_z) ; vec(q(R_z^T R)) ], q with w >= 0.
// Residual r = U e with U^T U = Omega, order [translation, rotation].
#pragma once

#include "strata/core/pose2.h"
#include "strata/core/se3.h"
#include "strata/graph/factor.h"

namespace strata {

class PriorFactorSE2 final : public Factor {
 public:
  PriorFactorSE2(Key key, const Pose2& prior, const Matrix3& information);
  int residualDimension() const override { return 3; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const Pose2& prior() const { return prior_; }
  const Matrix3& information() const { return information_; }

 private:
  Pose2 prior_;
  Matrix3 information_;
  Matrix3 sqrt_information_;
};

class PriorFactorSE3 final : public Factor {
 public:
  PriorFactorSE3(Key key, const SE3& prior, const Matrix6& information);
  int residualDimension() const override { return 6; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const SE3& prior() const { return prior_; }
  const Matrix6& information() const { return information_; }

 private:
  SE3 prior_;
  Matrix6 information_;
  Quaternion prior_inverse_;
  Matrix6 sqrt_information_;
};

}  // namespace strata
