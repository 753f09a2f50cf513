#include "strata/graph/pose_object_factor.h"

#include "strata/graph/information.h"

namespace strata {

PoseObjectFactor::PoseObjectFactor(Key pose, Key object, const Vector3& measured, const Matrix3& information)
    : Factor({pose, object}, {VariableType::Pose3, VariableType::Point3}),
      measured_(measured),
      information_(information),
      sqrt_information_(sqrtInformation(information)) {}

bool PoseObjectFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const Eigen::Map<const Quaternion> q(values[0]);
  const Eigen::Map<const Vector3> t(values[0] + 4);
  const Eigen::Map<const Vector3> o_w(values[1]);
  const Matrix3 Rt = q.toRotationMatrix().transpose();
  const Vector3 o_b = Rt * (o_w - t);
  Eigen::Map<Vector3>{residuals} = sqrt_information_ * (o_b - measured_);
  if (!jacobians) return true;
  if (jacobians[0]) {
    // T <- T Exp([rho; phi]): o_b <- Exp(-phi) (o_b - rho) = o_b - rho + [o_b]x phi to first order.
    Eigen::Matrix<double, 3, 6, Eigen::RowMajor> J;
    J.leftCols<3>() = -Matrix3::Identity();
    J.rightCols<3>() = SO3::hat(o_b);
    Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>>{jacobians[0]} = sqrt_information_ * J;
  }
  if (jacobians[1]) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jacobians[1]} = sqrt_information_ * Rt;
  }
  return true;
}

}  // namespace strata
