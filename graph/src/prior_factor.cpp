#include "strata/graph/prior_factor.h"

#include "rotation_error.h"
#include "strata/graph/information.h"

namespace strata {

PriorFactorSE2::PriorFactorSE2(Key key, const Pose2& prior, const Matrix3& information)
    : Factor({key}, {VariableType::Pose2}),
      prior_(prior),
      information_(information),
      sqrt_information_(sqrtInformation(information)) {}

bool PriorFactorSE2::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const double* x = values[0];
  const Matrix2 Rz_T = prior_.rotationMatrix().transpose();
  Vector3 e;
  e.head<2>() = Rz_T * (Vector2(x[0], x[1]) - prior_.translation());
  e.z() = wrapAngle(x[2] - prior_.theta());
  Eigen::Map<Vector3>{residuals} = sqrt_information_ * e;
  if (jacobians && jacobians[0]) {
    using Jacobian = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    Jacobian J = Jacobian::Identity();
    J.topLeftCorner<2, 2>() = Rz_T;
    Eigen::Map<Jacobian>{jacobians[0]} = sqrt_information_ * J;
  }
  return true;
}

PriorFactorSE3::PriorFactorSE3(Key key, const SE3& prior, const Matrix6& information)
    : Factor({key}, {VariableType::Pose3}),
      prior_(prior),
      information_(information),
      prior_inverse_(prior.rotation().quaternion().conjugate()),
      sqrt_information_(sqrtInformation(information)) {}

bool PriorFactorSE3::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const Eigen::Map<const Quaternion> q(values[0]);
  const Eigen::Map<const Vector3> t(values[0] + 4);
  const Matrix3 Rz_T = prior_.rotation().matrix().transpose();
  Matrix3 G;
  Vector6 e;
  e.head<3>() = Rz_T * (t - prior_.translation());
  e.tail<3>() = detail::quaternionError(prior_inverse_ * q, jacobians ? &G : nullptr);
  Eigen::Map<Vector6>{residuals} = sqrt_information_ * e;
  if (jacobians && jacobians[0]) {
    using Jacobian = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
    Jacobian J = Jacobian::Zero();
    J.topLeftCorner<3, 3>() = Rz_T * q.toRotationMatrix();  // body-frame translation increment
    J.bottomRightCorner<3, 3>() = G;
    Eigen::Map<Jacobian>{jacobians[0]} = sqrt_information_ * J;
  }
  return true;
}

}  // namespace strata
