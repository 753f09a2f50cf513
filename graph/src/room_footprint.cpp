#include "room_footprint.h"

#include <algorithm>
#include <limits>

#include <algorithm>
#include <cmath>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include "strata/core/angles.h"

namespace strata::detail {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polygon = CGAL::Polygon_2<Kernel>;

// Shared edges run opposite ways (each polygon counter-clockwise) to within this.
constexpr double kAntiparallelToleranceDeg = 10;
// Shorter edges have no direction.
constexpr double kMinEdgeLength = 1e-9;  // [m]

Polygon toCgal(const std::vector<Vector2>& corners) {
  Polygon p;
  for (const Vector2& c : corners) p.push_back(Kernel::Point_2(c.x(), c.y()));
  return p;
}

}  // namespace

std::optional<std::vector<Vector2>> counterClockwiseSimplePolygon(std::vector<Vector2> corners, std::string* why) {
  for (const Vector2& c : corners) {
    if (!c.allFinite()) {
      *why = "footprint corner is not finite";
      return std::nullopt;
    }
  }
  const Polygon p = toCgal(corners);
  if (corners.size() < 3 || !p.is_simple()) {
    *why = "footprint is not a simple polygon";
    return std::nullopt;
  }
  if (p.orientation() == CGAL::ZERO) {
    *why = "footprint has no area";
    return std::nullopt;
  }
  if (p.orientation() == CGAL::CLOCKWISE) std::reverse(corners.begin(), corners.end());
  return corners;
}

double polygonArea(const std::vector<Vector2>& polygon) { return std::abs(CGAL::to_double(toCgal(polygon).area())); }

bool polygonContains(const std::vector<Vector2>& polygon, const Vector2& p) {
  return toCgal(polygon).bounded_side(Kernel::Point_2(p.x(), p.y())) != CGAL::ON_UNBOUNDED_SIDE;
}

double distanceToBoundary(const std::vector<Vector2>& polygon, const Vector2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2 a = polygon[i], ab = polygon[(i + 1) % polygon.size()] - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * ab - p).norm());
  }
  return best;
}

bool polygonsShareEdge(const std::vector<Vector2>& a, const std::vector<Vector2>& b, double gap, double min_shared) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Vector2 p0 = a[i], p1 = a[(i + 1) % a.size()];
    const double length = (p1 - p0).norm();
    if (length < kMinEdgeLength) continue;
    const Vector2 u = (p1 - p0) / length, normal(-u.y(), u.x());
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vector2 q0 = b[j], q1 = b[(j + 1) % b.size()];
      const double q_length = (q1 - q0).norm();
      if (q_length < kMinEdgeLength || (q1 - q0).dot(u) / q_length > -std::cos(deg2rad(kAntiparallelToleranceDeg)))
        continue;
      if (std::abs(normal.dot(q0 - p0)) > gap || std::abs(normal.dot(q1 - p0)) > gap) continue;
      const double lo = std::max(0.0, std::min(u.dot(q0 - p0), u.dot(q1 - p0)));
      const double hi = std::min(length, std::max(u.dot(q0 - p0), u.dot(q1 - p0)));
      if (hi - lo >= min_shared) return true;
    }
  }
  return false;
}

}  // namespace strata::detail
