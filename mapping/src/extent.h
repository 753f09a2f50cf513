// Internal: small geometry on plane patches' extent boxes and footprints, shared by the mapper and the room detector.
#pragma once

#include <algorithm>
#include <utility>
#include <vector>

#include "strata/core/types.h"

namespace strata::detail {

// The interval the x-y box [lo, hi] covers along a horizontal direction u.
inline std::pair<double, double> spanAlong(const Vector3& lo, const Vector3& hi, const Vector2& u) {
  double a = 1e300, b = -1e300;
  for (int c = 0; c < 4; ++c) {
    const Vector2 q(c & 1 ? hi.x() : lo.x(), c & 2 ? hi.y() : lo.y());
    a = std::min(a, u.dot(q));
    b = std::max(b, u.dot(q));
  }
  return {a, b};
}

// The second largest side of the box [lo, hi]: a patch smaller than a threshold in it is too small for a wall.
inline double secondLargestSide(const Vector3& lo, const Vector3& hi) {
  Vector3 s = (hi - lo).cwiseAbs();
  std::sort(s.data(), s.data() + 3);
  return s[1];
}

// The polygon in counter-clockwise order (reversed when it is clockwise).
inline std::vector<Vector2> counterClockwise(std::vector<Vector2> polygon) {
  double area2 = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2 &u = polygon[i], &v = polygon[(i + 1) % polygon.size()];
    area2 += u.x() * v.y() - v.x() * u.y();
  }
  if (area2 < 0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

// Whether p lies in the convex counter-clockwise polygon (or on its boundary).
inline bool insideConvex(const std::vector<Vector2>& polygon, const Vector2& p) {
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2 e = polygon[(i + 1) % polygon.size()] - polygon[i], q = p - polygon[i];
    if (e.x() * q.y() - e.y() * q.x() < 0) return false;
  }
  return true;
}

}  // namespace strata::detail
