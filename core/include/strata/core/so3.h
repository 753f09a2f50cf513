// SO3: 3-D rotations stored as a unit quaternion, with the Lie-group operations used by the factors.
//
// Conventions: exp maps a rotation vector phi (axis * angle) to R = Exp(phi); the right Jacobian Jr(phi)
// satisfies Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d) for small d.
#pragma once

#include <iosfwd>

#include "strata/core/types.h"

namespace strata {

class SO3 {
 public:
  SO3() : q_(Quaternion::Identity()) {}

  static SO3 identity() { return SO3(); }
  // Normalizes q; throws InvalidArgument for a zero, NaN or infinite quaternion.
  static SO3 fromQuaternion(const Quaternion& q);
  // The rotation closest to M in the Frobenius norm (M need not be orthonormal), with det = +1.
  static SO3 fromMatrix(const Matrix3& M);
  static SO3 exp(const Vector3& phi);

  Vector3 log() const;
  SO3 inverse() const { return SO3(q_.conjugate(), Unchecked{}); }
  SO3 operator*(const SO3& other) const;
  Vector3 operator*(const Vector3& v) const { return q_ * v; }
  // this^-1 * other: the rotation from this frame to other's.
  SO3 between(const SO3& other) const { return inverse() * other; }

  Matrix3 matrix() const { return q_.toRotationMatrix(); }
  const Quaternion& quaternion() const { return q_; }
  // Adjoint: Ad(R) = R, so that R Exp(v) = Exp(R v) R.
  Matrix3 adjoint() const { return matrix(); }

  bool isApprox(const SO3& other, double tolerance = 1e-9) const;

  // [v]x, the skew-symmetric matrix with [v]x w = v x w.
  static Matrix3 hat(const Vector3& v);
  static Matrix3 rightJacobian(const Vector3& phi);
  static Matrix3 rightJacobianInverse(const Vector3& phi);
  // Jl(phi) = Jr(-phi); also the V matrix of SE3's exponential.
  static Matrix3 leftJacobian(const Vector3& phi) { return rightJacobian(-phi); }

 private:
  struct Unchecked {};
  SO3(const Quaternion& q, Unchecked) : q_(q) {}
  Quaternion q_;
};

std::ostream& operator<<(std::ostream& os, const SO3& rotation);

}  // namespace strata
