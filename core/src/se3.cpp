#include "strata/core/se3.h"

#include <cmath>
#include <ostream>

namespace strata {
namespace {

// Q(rho, phi), the off-diagonal block of SE3's left Jacobian (Barfoot, State Estimation for Robotics, 7.86).
Matrix3 leftJacobianQ(const Vector3& rho, const Vector3& phi) {
  const double t2 = phi.squaredNorm();
  const double t = std::sqrt(t2);
  double a, b, c;
  if (t < 1e-4) {
    a = 1.0 / 6.0 - t2 / 120.0;
    b = 1.0 / 24.0 - t2 / 720.0;
    c = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double s = std::sin(t), co = std::cos(t);
    a = (t - s) / (t2 * t);
    b = (t2 + 2.0 * co - 2.0) / (2.0 * t2 * t2);
    c = (2.0 * t - 3.0 * s + t * co) / (2.0 * t2 * t2 * t);
  }
  const Matrix3 P = SO3::hat(phi), Rh = SO3::hat(rho);
  const Matrix3 PR = P * Rh, RP = Rh * P, PRP = PR * P;
  return 0.5 * Rh + a * (PR + RP + PRP) + b * (P * PR + RP * P - 3.0 * PRP) + c * (PRP * P + P * PRP);
}

}  // namespace

SE3 SE3::exp(const Vector6& xi) {
  const Vector3 rho = xi.head<3>(), phi = xi.tail<3>();
  return SE3(SO3::exp(phi), SO3::leftJacobian(phi) * rho);
}

Vector6 SE3::log() const {
  Vector6 xi;
  const Vector3 phi = rotation_.log();
  // Jl(phi)^-1 = Jr(-phi)^-1 = Jr(phi)^-1 evaluated at -phi.
  xi.head<3>() = SO3::rightJacobianInverse(-phi) * translation_;
  xi.tail<3>() = phi;
  return xi;
}

SE3 SE3::inverse() const {
  const SO3 inv = rotation_.inverse();
  return SE3(inv, -(inv * translation_));
}

SE3 SE3::operator*(const SE3& other) const {
  return SE3(rotation_ * other.rotation_, rotation_ * other.translation_ + translation_);
}

Matrix4 SE3::matrix() const {
  Matrix4 m = Matrix4::Identity();
  m.topLeftCorner<3, 3>() = rotation_.matrix();
  m.topRightCorner<3, 1>() = translation_;
  return m;
}

Matrix6 SE3::adjoint() const {
  const Matrix3 R = rotation_.matrix();
  Matrix6 ad = Matrix6::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = SO3::hat(translation_) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

bool SE3::isApprox(const SE3& other, double tolerance) const {
  return rotation_.isApprox(other.rotation_, tolerance) && (translation_ - other.translation_).norm() <= tolerance;
}

Matrix6 SE3::rightJacobian(const Vector6& xi) {
  // Jr(xi) = Jl(-xi) = [[Jl(-phi), Q(-rho, -phi)], [0, Jl(-phi)]].
  const Vector3 rho = xi.head<3>(), phi = xi.tail<3>();
  const Matrix3 J = SO3::rightJacobian(phi);
  Matrix6 out = Matrix6::Zero();
  out.topLeftCorner<3, 3>() = J;
  out.topRightCorner<3, 3>() = leftJacobianQ(-rho, -phi);
  out.bottomRightCorner<3, 3>() = J;
  return out;
}

std::ostream& operator<<(std::ostream& os, const SE3& pose) {
  const Vector3& t = pose.translation();
  return os << "SE3(t=[" << t.x() << ", " << t.y() << ", " << t.z() << "], " << pose.rotation() << ")";
}

}  // namespace strata
