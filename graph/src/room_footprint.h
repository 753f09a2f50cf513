// Footprint polygons of rooms (CGAL behind a small interface, so CGAL stays in one .cpp file).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "strata/core/types.h"

namespace strata::detail {

// The corners in counter-clockwise order; nothing when they do not form a simple polygon with a positive area (then
// *why says what is wrong).
std::optional<std::vector<Vector2>> counterClockwiseSimplePolygon(std::vector<Vector2> corners, std::string* why);
double polygonArea(const std::vector<Vector2>& polygon);
// Inside or on the boundary.
bool polygonContains(const std::vector<Vector2>& polygon, const Vector2& p);
// The distance from p to the polygon's boundary.
double distanceToBoundary(const std::vector<Vector2>& polygon, const Vector2& p);
// Some edge of a and some edge of b are antiparallel (within 10 degrees), at most `gap` apart, and overlap along
// their direction by at least `min_shared`.
bool polygonsShareEdge(const std::vector<Vector2>& a, const std::vector<Vector2>& b, double gap, double min_shared);

}  // namespace strata::detail
