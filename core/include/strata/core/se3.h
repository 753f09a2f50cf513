// SE3: rigid transforms (rotation + translation). Tangent vectors are ordered xi = [rho; phi]
// (translation part first, as in g2o and Sophus), and exp(xi) = [Exp(phi), Jl(phi) rho].
#pragma once

#include <iosfwd>

#include "strata/core/so3.h"

namespace strata {

class SE3 {
 public:
  SE3() : translation_(Vector3::Zero()) {}
  SE3(const SO3& rotation, const Vector3& translation) : rotation_(rotation), translation_(translation) {}

  static SE3 identity() { return SE3(); }
  static SE3 exp(const Vector6& xi);
  Vector6 log() const;

  const SO3& rotation() const { return rotation_; }
  const Vector3& translation() const { return translation_; }

  SE3 inverse() const;
  SE3 operator*(const SE3& other) const;
  Vector3 operator*(const Vector3& point) const { return rotation_ * point + translation_; }
  // this^-1 * other.
  SE3 between(const SE3& other) const { return inverse() * other; }

  Matrix4 matrix() const;
  // Ad(T) with T Exp(xi) = Exp(Ad(T) xi) T, in the [rho; phi] order.
  Matrix6 adjoint() const;
  bool isApprox(const SE3& other, double tolerance = 1e-9) const;

  // Right Jacobian: Exp(xi + d) ~= Exp(xi) Exp(Jr(xi) d).
  static Matrix6 rightJacobian(const Vector6& xi);

 private:
  SO3 rotation_;
  Vector3 translation_;
};

std::ostream& operator<<(std::ostream& os, const SE3& pose);

}  // namespace strata
