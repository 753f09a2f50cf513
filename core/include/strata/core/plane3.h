// Plane3: an infinite plane in Hesse form, n . x + d = 0 with a unit normal n.
//
// Sign convention (the only place it is defined): a plane and its negation (-n, -d) are the same set, and
// canonical() picks d > 0 (the origin on the side the normal points to), ties broken by the normal's first
// non-zero coordinate being positive. Minimal update: retract(delta) moves the normal along the great
// circle given by delta[0..1] in the tangent basis of S2 at n, and adds delta[2] to d.
#pragma once

#include <iosfwd>

#include "strata/core/se3.h"

namespace strata {

class Plane3 {
 public:
  // Throws InvalidArgument for a zero or non-finite normal or a non-finite distance; normalizes n (and scales d).
  Plane3(const Vector3& normal, double distance);

  static Plane3 fromPointNormal(const Vector3& point, const Vector3& normal);

  const Vector3& normal() const { return normal_; }
  double distance() const { return distance_; }
  // Signed distance of a point: positive on the side the normal points to.
  double signedDistance(const Vector3& point) const { return normal_.dot(point) + distance_; }

  // The same plane with the canonical sign.
  Plane3 canonical() const;
  // The plane given in frame k, expressed in frame w by T_wk: n_w = R n_k, d_w = d_k - n_w . t.
  Plane3 transformedBy(const SE3& T_wk) const;

  // An orthonormal basis (as columns) of the tangent plane of S2 at the normal, a smooth function of n.
  Eigen::Matrix<double, 3, 2> tangentBasis() const;
  Plane3 retract(const Vector3& delta) const;
  // The inverse of retract: the delta with this->retract(delta) == other (up to the canonical sign of other).
  Vector3 localCoordinates(const Plane3& other) const;

  bool isApprox(const Plane3& other, double tolerance = 1e-9) const;

 private:
  Vector3 normal_;
  double distance_;
};

std::ostream& operator<<(std::ostream& os, const Plane3& plane);

}  // namespace strata
