#include "strata/core/pose2.h"

#include <cmath>
#include <ostream>

namespace strata {
namespace {

// sin(t)/t and (1 - cos(t))/t, with their series near zero.
void sincCoefficients(double t, double* a, double* b) {
  if (std::abs(t) < 1e-5) {
    *a = 1.0 - t * t / 6.0;
    *b = 0.5 * t - t * t * t / 24.0;
  } else {
    *a = std::sin(t) / t;
    *b = (1.0 - std::cos(t)) / t;
  }
}

}  // namespace

double wrapAngle(double angle) {
  double a = std::remainder(angle, 2.0 * M_PI);  // in [-pi, pi]
  if (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

Pose2 Pose2::exp(const Vector3& xi) {
  double a, b;
  sincCoefficients(xi.z(), &a, &b);
  // V = [[a, -b], [b, a]].
  return Pose2(a * xi.x() - b * xi.y(), b * xi.x() + a * xi.y(), xi.z());
}

Vector3 Pose2::log() const {
  double a, b;
  sincCoefficients(theta_, &a, &b);
  const double det = a * a + b * b;
  // V^-1 = [[a, b], [-b, a]] / det.
  return Vector3((a * x_ + b * y_) / det, (-b * x_ + a * y_) / det, theta_);
}

Matrix2 Pose2::rotationMatrix() const {
  const double c = std::cos(theta_), s = std::sin(theta_);
  Matrix2 R;
  R << c, -s, s, c;
  return R;
}

Pose2 Pose2::inverse() const {
  const Vector2 t = -(rotationMatrix().transpose() * translation());
  return Pose2(t, -theta_);
}

Pose2 Pose2::operator*(const Pose2& other) const {
  return Pose2(rotationMatrix() * other.translation() + translation(), theta_ + other.theta_);
}

Matrix3 Pose2::matrix() const {
  Matrix3 m = Matrix3::Identity();
  m.topLeftCorner<2, 2>() = rotationMatrix();
  m.topRightCorner<2, 1>() = translation();
  return m;
}

Matrix3 Pose2::adjoint() const {
  Matrix3 ad = Matrix3::Identity();
  ad.topLeftCorner<2, 2>() = rotationMatrix();
  ad(0, 2) = y_;
  ad(1, 2) = -x_;
  return ad;
}

bool Pose2::isApprox(const Pose2& other, double tolerance) const {
  return (translation() - other.translation()).norm() <= tolerance &&
         std::abs(wrapAngle(theta_ - other.theta_)) <= tolerance;
}

Matrix3 Pose2::rightJacobian(const Vector3& xi) {
  const double t = xi.z(), r1 = xi.x(), r2 = xi.y();
  Matrix3 J = Matrix3::Identity();
  if (std::abs(t) < 1e-5) {
    // Series to first order in theta.
    J(0, 1) = 0.5 * t;
    J(1, 0) = -0.5 * t;
    J(0, 2) = -0.5 * r2 + t * r1 / 6.0;
    J(1, 2) = 0.5 * r1 + t * r2 / 6.0;
    J(0, 0) = J(1, 1) = 1.0 - t * t / 6.0;
    return J;
  }
  const double s = std::sin(t), c = std::cos(t), t2 = t * t;
  J(0, 0) = s / t;
  J(0, 1) = (1.0 - c) / t;
  J(1, 0) = -(1.0 - c) / t;
  J(1, 1) = s / t;
  J(0, 2) = (t * r1 - r2 + r2 * c - r1 * s) / t2;
  J(1, 2) = (r1 + t * r2 - r1 * c - r2 * s) / t2;
  return J;
}

std::ostream& operator<<(std::ostream& os, const Pose2& pose) {
  return os << "Pose2(x=" << pose.x() << ", y=" << pose.y() << ", theta=" << pose.theta() << ")";
}

}  // namespace strata
