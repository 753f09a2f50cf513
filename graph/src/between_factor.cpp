#include "strata/graph/between_factor.h"

#include "rotation_error.h"
#include "strata/graph/information.h"

namespace strata {
namespace {

// d R(theta) / d theta = R(theta) S, with S the 2-D generator.
const Matrix2 kGenerator2 = (Matrix2() << 0, -1, 1, 0).finished();

}  // namespace

BetweenFactorSE2::BetweenFactorSE2(Key from, Key to, const Pose2& measured, const Matrix3& information)
    : Factor({from, to}, {VariableType::Pose2, VariableType::Pose2}),
      measured_(measured),
      information_(information),
      measured_rotation_transpose_(measured.rotationMatrix().transpose()),
      sqrt_information_(sqrtInformation(information)) {}

bool BetweenFactorSE2::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const double* xi = values[0];
  const double* xj = values[1];
  const double c = std::cos(xi[2]), s = std::sin(xi[2]);
  Matrix2 Ri_T;
  Ri_T << c, s, -s, c;
  const Vector2 dt(xj[0] - xi[0], xj[1] - xi[1]);
  const Vector2 local = Ri_T * dt;
  Vector3 e;
  e.head<2>() = measured_rotation_transpose_ * (local - measured_.translation());
  e.z() = wrapAngle(xj[2] - xi[2] - measured_.theta());
  Eigen::Map<Vector3>{residuals} = sqrt_information_ * e;
  if (!jacobians) return true;

  const Matrix2 A = measured_rotation_transpose_ * Ri_T;
  using Jacobian = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  if (jacobians[0]) {
    Jacobian J = Jacobian::Zero();
    J.topLeftCorner<2, 2>() = -A;
    // d(R_i^T)/d th_i = (R_i S)^T = -S R_i^T.
    J.topRightCorner<2, 1>() = -measured_rotation_transpose_ * kGenerator2 * local;
    J(2, 2) = -1.0;
    Eigen::Map<Jacobian>{jacobians[0]} = sqrt_information_ * J;
  }
  if (jacobians[1]) {
    Jacobian J = Jacobian::Zero();
    J.topLeftCorner<2, 2>() = A;
    J(2, 2) = 1.0;
    Eigen::Map<Jacobian>{jacobians[1]} = sqrt_information_ * J;
  }
  return true;
}

BetweenFactorSE3::BetweenFactorSE3(Key from, Key to, const SE3& measured, const Matrix6& information)
    : Factor({from, to}, {VariableType::Pose3, VariableType::Pose3}),
      measured_(measured),
      information_(information),
      measured_rotation_transpose_(measured.rotation().matrix().transpose()),
      measured_inverse_(measured.rotation().quaternion().conjugate()),
      sqrt_information_(sqrtInformation(information)) {}

bool BetweenFactorSE3::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const Eigen::Map<const Quaternion> qi(values[0]), qj(values[1]);
  const Eigen::Map<const Vector3> ti(values[0] + 4), tj(values[1] + 4);
  const Matrix3 Ri_T = qi.toRotationMatrix().transpose();
  const Vector3 local = Ri_T * (tj - ti);
  const Quaternion qE = measured_inverse_ * qi.conjugate() * qj;
  Matrix3 G;
  Vector6 e;
  e.head<3>() = measured_rotation_transpose_ * (local - measured_.translation());
  e.tail<3>() = detail::quaternionError(qE, jacobians ? &G : nullptr);
  Eigen::Map<Vector6>{residuals} = sqrt_information_ * e;
  if (!jacobians) return true;

  using Jacobian = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  // Translation increments are in the body frame (t <- t + R rho): d e_t / d rho_i = -R~^T, d rho_j = R~^T R_i^T R_j.
  if (jacobians[0]) {
    Jacobian J = Jacobian::Zero();
    J.topLeftCorner<3, 3>() = -measured_rotation_transpose_;
    J.topRightCorner<3, 3>() = measured_rotation_transpose_ * SO3::hat(local);
    // Perturbing R_i on the right moves E by Exp(-E^T R~^T d) on the right.
    J.bottomRightCorner<3, 3>() = -G * qE.toRotationMatrix().transpose() * measured_rotation_transpose_;
    Eigen::Map<Jacobian>{jacobians[0]} = sqrt_information_ * J;
  }
  if (jacobians[1]) {
    Jacobian J = Jacobian::Zero();
    J.topLeftCorner<3, 3>() = measured_rotation_transpose_ * Ri_T * qj.toRotationMatrix();
    J.bottomRightCorner<3, 3>() = G;
    Eigen::Map<Jacobian>{jacobians[1]} = sqrt_information_ * J;
  }
  return true;
}

}  // namespace strata
