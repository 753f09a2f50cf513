// Internal: small geometry on plane patches' extent boxes and footprints, shared by the mapper and the room detector.
#pragma once

#include <algorithm>
#include <cmath>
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

// Twice the polygon's signed area (positive when counter-clockwise).
inline double twiceSignedArea(const std::vector<Vector2>& polygon) {
  double area2 = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2 &u = polygon[i], &v = polygon[(i + 1) % polygon.size()];
    area2 += u.x() * v.y() - v.x() * u.y();
  }
  return area2;
}

// The polygon in counter-clockwise order (reversed when it is clockwise).
inline std::vector<Vector2> counterClockwise(std::vector<Vector2> polygon) {
  if (twiceSignedArea(polygon) < 0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

// Whether p lies in the simple polygon (either orientation; crossing number, boundary points either way).
inline bool insidePolygon(const std::vector<Vector2>& polygon, const Vector2& p) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vector2 &a = polygon[i], &b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y())) {
      inside = !inside;
    }
  }
  return inside;
}

inline double polygonArea(const std::vector<Vector2>& polygon) { return 0.5 * std::abs(twiceSignedArea(polygon)); }

// The area of a simple polygon (any shape) inside a convex counter-clockwise one: the polygon clipped by each of
// the convex one's edges in turn (Sutherland-Hodgman; exact in area for a non-convex subject).
inline double areaInsideConvex(const std::vector<Vector2>& polygon, const std::vector<Vector2>& convex) {
  std::vector<Vector2> out = polygon;
  for (std::size_t i = 0; i < convex.size() && !out.empty(); ++i) {
    const Vector2 a = convex[i], b = convex[(i + 1) % convex.size()];
    auto side = [&](const Vector2& p) { return (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x(); };
    std::vector<Vector2> next;
    for (std::size_t j = 0; j < out.size(); ++j) {
      const Vector2 p = out[j], q = out[(j + 1) % out.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) next.push_back(p);
      if ((sp >= 0) != (sq >= 0)) next.push_back(p + (q - p) * (sp / (sp - sq)));
    }
    out = next;
  }
  return out.size() >= 3 ? polygonArea(out) : 0.0;
}

}  // namespace strata::detail
