// Relative-pose constraints of SE-Sync's objective (Rosen et al., IJRR 2019, Problem 1):
//   f = kappa |R_j - R_i R~|_F^2 + tau |t_j - t_i - R_i t~|^2,
// with the scalar weights kappa and tau of seSyncWeights(); |r|^2 is exactly the edge's term of f (no 1/2).
//
// The rotation term is written compactly. With E = R~^T R_i^T R_j of angle phi, orthogonal invariance gives
// |R_j - R_i R~|_F^2 = |E - I|_F^2 = 8 sin^2(phi/2), and sin^2(phi/2) = |vec(q(E))|^2 for the unit quaternion of E.
// So the residual is
//   [ sqrt(tau) R~^T (R_i^T (t_j - t_i) - t~) ; sqrt(8 kappa) vec(q(E)) ]   (3-D, 6 residuals instead of 12)
//   [ sqrt(tau) R~^T (R_i^T (t_j - t_i) - t~) ; sqrt(8 kappa) sin(phi/2) ]  (2-D, 3 residuals instead of 6)
// with q(E) taken with w >= 0 and phi wrapped to (-pi, pi]; the translation part is t_j - t_i - R_i t~ rotated
// into the measurement's frame, which leaves its norm unchanged. The value is the same function as the Frobenius
// form everywhere; only the sign of the rotation residual flips at phi = pi, where the term is at its maximum.
// In 3-D this is exactly g2o's error with the information diag(tau I3, 8 kappa I3). Both forms give Levenberg-
// Marquardt a more nearly linear residual than the world-frame translation error, and half the residuals.
#pragma once

#include "strata/core/pose2.h"
#include "strata/core/se3.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/factor.h"

namespace strata {

class ChordalBetweenFactorSE2 final : public Factor {
 public:
  // Throws InvalidArgument when kappa or tau is not positive and finite.
  ChordalBetweenFactorSE2(Key from, Key to, const Pose2& measured, double kappa, double tau);
  int residualDimension() const override { return 3; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const Pose2& measured() const { return measured_; }
  double kappa() const { return kappa_; }
  double tau() const { return tau_; }

 private:
  Pose2 measured_;
  double kappa_, tau_;
  Vector2 local_offset_;  // R~^T t~
  double sqrt_8kappa_;
  double sqrt_tau_;
};

class ChordalBetweenFactorSE3 final : public Factor {
 public:
  // Throws InvalidArgument when kappa or tau is not positive and finite.
  ChordalBetweenFactorSE3(Key from, Key to, const SE3& measured, double kappa, double tau);
  int residualDimension() const override { return 6; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const SE3& measured() const { return between_.measured(); }
  double kappa() const { return kappa_; }
  double tau() const { return tau_; }

 private:
  static Matrix6 seSyncInformation(double kappa, double tau);
  BetweenFactorSE3 between_;
  double kappa_, tau_;
};

}  // namespace strata
