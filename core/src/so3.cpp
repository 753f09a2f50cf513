#include "strata/core/so3.h"

#include <cmath>
#include <limits>
#include <ostream>

#include <Eigen/SVD>

#include "strata/core/errors.h"

namespace strata {
namespace {

// Below this angle the closed forms lose precision and their Taylor series take over.
constexpr double kSmallAngle = 1e-5;

}  // namespace

SO3 SO3::fromQuaternion(const Quaternion& q) {
  const double squared = q.squaredNorm();
  if (!std::isfinite(squared) || squared < 1e-24) throw InvalidArgument("quaternion is zero, NaN or infinite");
  // Already unit to machine precision: keep the bits, so that normalizing twice changes nothing (exact round trips).
  if (std::abs(squared - 1.0) <= 4 * std::numeric_limits<double>::epsilon()) return SO3(q, Unchecked{});
  return SO3(Quaternion(q.coeffs() / std::sqrt(squared)), Unchecked{});
}

SO3 SO3::fromMatrix(const Matrix3& M) {
  Eigen::JacobiSVD<Matrix3> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 S = Matrix3::Identity();
  S(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Matrix3 R = svd.matrixU() * S * svd.matrixV().transpose();
  return fromQuaternion(Quaternion(R));
}

SO3 SO3::exp(const Vector3& phi) {
  const double theta = phi.norm();
  const double half = 0.5 * theta;
  // sin(theta/2)/theta, with its series near zero.
  const double k = theta < kSmallAngle ? 0.5 - theta * theta / 48.0 : std::sin(half) / theta;
  Quaternion q(std::cos(half), k * phi.x(), k * phi.y(), k * phi.z());
  return SO3(q.normalized(), Unchecked{});
}

Vector3 SO3::log() const {
  // Take the representative with w >= 0 so that the angle lies in [0, pi].
  const double sign = q_.w() < 0 ? -1.0 : 1.0;
  const double w = sign * q_.w();
  const Vector3 v = sign * q_.vec();
  const double s = v.norm();
  if (s < kSmallAngle) return (2.0 / w - 2.0 / 3.0 * s * s / (w * w * w)) * v;
  const double theta = 2.0 * std::atan2(s, w);
  return (theta / s) * v;
}

SO3 SO3::operator*(const SO3& other) const {
  Quaternion q = q_ * other.q_;
  // Renormalizing here keeps long chains of compositions on the group.
  return SO3(q.normalized(), Unchecked{});
}

bool SO3::isApprox(const SO3& other, double tolerance) const { return (inverse() * other).log().norm() <= tolerance; }

Matrix3 SO3::hat(const Vector3& v) {
  Matrix3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Matrix3 SO3::rightJacobian(const Vector3& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Matrix3 W = hat(phi);
  double a, b;  // Jr = I - a W + b W^2
  if (theta < kSmallAngle) {
    a = 0.5 - theta2 / 24.0;
    b = 1.0 / 6.0 - theta2 / 120.0;
  } else {
    a = (1.0 - std::cos(theta)) / theta2;
    b = (theta - std::sin(theta)) / (theta2 * theta);
  }
  return Matrix3::Identity() - a * W + b * W * W;
}

Matrix3 SO3::rightJacobianInverse(const Vector3& phi) {
  const double theta2 = phi.squaredNorm();
  const double theta = std::sqrt(theta2);
  const Matrix3 W = hat(phi);
  double c;  // Jr^-1 = I + W/2 + c W^2
  if (theta < kSmallAngle) {
    c = 1.0 / 12.0 + theta2 / 720.0;
  } else {
    // (1 + cos t) / sin t = cot(t/2), written so that it stays finite at t = pi.
    c = 1.0 / theta2 - std::cos(0.5 * theta) / (2.0 * theta * std::sin(0.5 * theta));
  }
  return Matrix3::Identity() + 0.5 * W + c * W * W;
}

std::ostream& operator<<(std::ostream& os, const SO3& rotation) {
  const Quaternion& q = rotation.quaternion();
  return os << "SO3(qw=" << q.w() << ", qx=" << q.x() << ", qy=" << q.y() << ", qz=" << q.z() << ")";
}

}  // namespace strata
