#include "strata/graph/reprojection_factor.h"

#include <cmath>
#include <string>

#include "strata/core/errors.h"

namespace strata {

ReprojectionFactor::ReprojectionFactor(Key pose, Key landmark, const Vector2& measured, const PinholeCamera& camera,
                                       const SE3& T_body_camera, double sigma, double weight)
    : Factor({pose, landmark}, {VariableType::Pose3, VariableType::Point3}),
      measured_(measured),
      camera_(camera),
      T_body_camera_(T_body_camera),
      sigma_(sigma) {
  if (!(sigma > 0))
    throw InvalidArgument("ReprojectionFactor: sigma must be positive (got " + std::to_string(sigma) + ")");
  const SE3 T_cb = T_body_camera.inverse();
  R_cb_ = T_cb.rotation().matrix();
  t_cb_ = T_cb.translation();
  setWeight(weight);
}

void ReprojectionFactor::setWeight(double weight) {
  if (!(weight > 0))
    throw InvalidArgument("ReprojectionFactor: weight must be positive (got " + std::to_string(weight) + ")");
  weight_ = weight;
  scale_ = std::sqrt(weight) / sigma_;
}

std::shared_ptr<ReprojectionFactor> ReprojectionFactor::withWeight(double weight) const {
  auto out = std::make_shared<ReprojectionFactor>(*this);
  out->setWeight(weight);
  return out;
}

bool ReprojectionFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const Eigen::Map<const Quaternion> q(values[0]);
  const Eigen::Map<const Vector3> t(values[0] + 4);
  const Eigen::Map<const Vector3> X(values[1]);
  const Matrix3 R_wb = q.toRotationMatrix();
  const Vector3 p_b = R_wb.transpose() * (X - t);
  const Vector3 p_c = R_cb_ * p_b + t_cb_;
  if (!(p_c.z() > 1e-3)) return false;
  Eigen::Map<Vector2>{residuals} = scale_ * (camera_.project(p_c) - measured_);
  if (!jacobians) return true;
  const Eigen::Matrix<double, 2, 3> J_c = scale_ * camera_.projectionJacobian(p_c) * R_cb_;  // d r / d p_b
  if (jacobians[0]) {
    // T_wb <- T_wb Exp([rho; phi]): p_b <- p_b - rho + [p_b]x phi to first order.
    Eigen::Map<Eigen::Matrix<double, 2, 6, Eigen::RowMajor>> J(jacobians[0]);
    J.leftCols<3>() = -J_c;
    J.rightCols<3>() = J_c * SO3::hat(p_b);
  }
  if (jacobians[1]) Eigen::Map<Eigen::Matrix<double, 2, 3, Eigen::RowMajor>>{jacobians[1]} = J_c * R_wb.transpose();
  return true;
}

}  // namespace strata
