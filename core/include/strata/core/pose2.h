// Pose2: planar rigid transforms (x, y, theta). Tangent vectors are ordered [rho_x, rho_y, theta],
// and exp(xi) = [V(theta) rho, theta].
#pragma once

#include <iosfwd>

#include "strata/core/types.h"

namespace strata {

// Wraps an angle to (-pi, pi].
double wrapAngle(double angle);

class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double theta) : x_(x), y_(y), theta_(wrapAngle(theta)) {}
  Pose2(const Vector2& t, double theta) : Pose2(t.x(), t.y(), theta) {}

  static Pose2 identity() { return Pose2(); }
  static Pose2 exp(const Vector3& xi);
  Vector3 log() const;

  double x() const { return x_; }
  double y() const { return y_; }
  double theta() const { return theta_; }
  Vector2 translation() const { return Vector2(x_, y_); }
  Matrix2 rotationMatrix() const;
  // [x, y, theta].
  Vector3 vector() const { return Vector3(x_, y_, theta_); }

  Pose2 inverse() const;
  Pose2 operator*(const Pose2& other) const;
  Vector2 operator*(const Vector2& point) const { return rotationMatrix() * point + translation(); }
  Pose2 between(const Pose2& other) const { return inverse() * other; }

  Matrix3 matrix() const;
  Matrix3 adjoint() const;
  bool isApprox(const Pose2& other, double tolerance = 1e-9) const;

  // Exp(xi + d) ~= Exp(xi) Exp(Jr(xi) d).
  static Matrix3 rightJacobian(const Vector3& xi);

 private:
  double x_ = 0, y_ = 0, theta_ = 0;
};

std::ostream& operator<<(std::ostream& os, const Pose2& pose);

}  // namespace strata
