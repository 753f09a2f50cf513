#include "strata/graph/pose_plane_factor.h"

#include "strata/graph/information.h"

namespace strata {

PosePlaneFactor::PosePlaneFactor(Key pose, Key plane, const Plane3& measured, const Matrix3& information)
    : Factor({pose, plane}, {VariableType::Pose3, VariableType::Plane3}),
      measured_(measured),
      information_(information),
      basis_transpose_(measured.tangentBasis().transpose()),
      sqrt_information_(sqrtInformation(information)) {}

bool PosePlaneFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const Eigen::Map<const Quaternion> q(values[0]);
  const Eigen::Map<const Vector3> t(values[0] + 4);
  const Eigen::Map<const Vector3> n_w(values[1]);
  const double d_w = values[1][3];
  const Matrix3 R = q.toRotationMatrix();
  const Vector3 n_k = R.transpose() * n_w;
  Vector3 e;
  e.head<2>() = basis_transpose_ * n_k;
  e.z() = d_w + n_w.dot(t) - measured_.distance();
  Eigen::Map<Vector3>{residuals} = sqrt_information_ * e;
  if (!jacobians) return true;
  if (jacobians[0]) {
    // T <- T Exp([rho; phi]): n_k <- n_k + [n_k]x phi, d_k <- d_k + n_k . rho.
    Eigen::Matrix<double, 3, 6, Eigen::RowMajor> J = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>::Zero();
    J.block<2, 3>(0, 3) = basis_transpose_ * SO3::hat(n_k);
    J.block<1, 3>(2, 0) = n_k.transpose();
    Eigen::Map<Eigen::Matrix<double, 3, 6, Eigen::RowMajor>>{jacobians[0]} = sqrt_information_ * J;
  }
  if (jacobians[1]) {
    // n_w <- n_w + B(n_w) dn, d_w <- d_w + dd (Plane3::retract to first order).
    const Eigen::Matrix<double, 3, 2> B = Plane3(n_w, d_w).tangentBasis();
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> J = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>::Zero();
    J.block<2, 2>(0, 0) = basis_transpose_ * R.transpose() * B;
    J.block<1, 2>(2, 0) = t.transpose() * B;
    J(2, 2) = 1.0;
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>{jacobians[1]} = sqrt_information_ * J;
  }
  return true;
}

}  // namespace strata
