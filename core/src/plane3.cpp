#include "strata/core/plane3.h"

#include <cmath>
#include <limits>
#include <ostream>

#include "strata/core/errors.h"

namespace strata {

Plane3::Plane3(const Vector3& normal, double distance) {
  const double norm = normal.norm();
  if (!std::isfinite(norm) || norm < 1e-12 || !std::isfinite(distance)) {
    throw InvalidArgument("plane needs a finite, non-zero normal and a finite distance");
  }
  // An already unit normal is kept as it is, so that a plane read back from its parameters is bit-identical.
  const bool unit = std::abs(normal.squaredNorm() - 1.0) <= 4 * std::numeric_limits<double>::epsilon();
  normal_ = unit ? normal : Vector3(normal / norm);
  distance_ = unit ? distance : distance / norm;
}

Plane3 Plane3::fromPointNormal(const Vector3& point, const Vector3& normal) {
  const Plane3 unit(normal, 0.0);
  return Plane3(unit.normal(), -unit.normal().dot(point));
}

Plane3 Plane3::canonical() const {
  bool flip = distance_ < 0;
  if (distance_ == 0) {
    for (int i = 0; i < 3; ++i) {
      if (normal_[i] != 0) {
        flip = normal_[i] < 0;
        break;
      }
    }
  }
  return flip ? Plane3(-normal_, -distance_) : *this;
}

Plane3 Plane3::transformedBy(const SE3& T_wk) const {
  const Vector3 n_w = T_wk.rotation() * normal_;
  return Plane3(n_w, distance_ - n_w.dot(T_wk.translation()));
}

Eigen::Matrix<double, 3, 2> Plane3::tangentBasis() const {
  // Pick the axis least aligned with n, so the cross products are well conditioned.
  Eigen::Index axis;
  normal_.cwiseAbs().minCoeff(&axis);
  const Vector3 b1 = normal_.cross(Vector3::Unit(axis)).normalized();
  const Vector3 b2 = normal_.cross(b1);
  Eigen::Matrix<double, 3, 2> basis;
  basis << b1, b2;
  return basis;
}

Plane3 Plane3::retract(const Vector3& delta) const {
  const Vector3 v = tangentBasis() * delta.head<2>();
  const double angle = v.norm();
  Vector3 n = normal_;
  if (angle > 1e-15) n = std::cos(angle) * normal_ + std::sin(angle) / angle * v;
  return Plane3(n, distance_ + delta.z());
}

Vector3 Plane3::localCoordinates(const Plane3& other) const {
  // Logarithm on S2: the tangent vector at n pointing to other's normal, of length equal to the angle.
  const Vector3& m = other.normal();
  const double c = normal_.dot(m);
  const Vector3 perp = m - c * normal_;
  const double s = perp.norm();
  const double angle = std::atan2(s, c);
  const Vector3 v = s > 1e-15 ? Vector3(angle / s * perp) : Vector3::Zero();
  const Vector2 coords = tangentBasis().transpose() * v;
  return Vector3(coords.x(), coords.y(), other.distance() - distance_);
}

bool Plane3::isApprox(const Plane3& other, double tolerance) const {
  const Plane3 a = canonical(), b = other.canonical();
  return (a.normal() - b.normal()).norm() <= tolerance && std::abs(a.distance() - b.distance()) <= tolerance;
}

std::ostream& operator<<(std::ostream& os, const Plane3& plane) {
  const Vector3& n = plane.normal();
  return os << "Plane3(n=[" << n.x() << ", " << n.y() << ", " << n.z() << "], d=" << plane.distance() << ")";
}

}  // namespace strata
