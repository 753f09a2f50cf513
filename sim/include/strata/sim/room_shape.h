// Room shapes of a rectilinear building: a room's footprint is a union of axis-aligned rectangles ("parts") that do
// not overlap and join along edges into one region without holes: a rectangle, an L, a U, a T. Walls, gt planes,
// landmarks and the route all follow the union's boundary, not the parts' own sides.
#pragma once

#include <string>
#include <vector>

#include "strata/core/types.h"
#include "strata/sim/scene.h"

namespace strata::sim {

// A straight piece of a room's boundary: on the line y = coordinate (along_x) or x = coordinate, from begin to end
// along it; the room lies on the side `inward` (+1: towards larger y or x, -1: smaller).
struct BoundaryEdge {
  bool along_x = true;
  double coordinate = 0;
  double begin = 0, end = 0;
  int inward = 1;
  double length() const { return end - begin; }
};

// The boundary of the union, collinear touching pieces merged, in a fixed order: the faces looking +x (x = min
// sides), -x, +y, -y, each by coordinate then begin. A rectangle gives its -x, +x, -y, +y sides in that order.
std::vector<BoundaryEdge> boundaryEdges(const std::vector<Rect>& parts);

// The boundary as one counter-clockwise polygon, from the lowest (then leftmost) corner of a +y-facing edge; a
// rectangle gives (min, min), (max, min), (max, max), (min, max). Throws InvalidArgument naming `where` when the
// parts overlap, do not join into one region, touch only at a corner, or enclose a hole.
std::vector<Vector2> outline(const std::vector<Rect>& parts, const std::string& where = "room");

// The rectangles of a rectilinear polygon (vertices in order, either orientation, every edge along x or y), cut
// in vertical strips and merged where neighbouring strips agree. Throws InvalidArgument naming `where` when an edge
// is slanted or of zero length, or the polygon crosses itself.
std::vector<Rect> rectanglesOf(const std::vector<Vector2>& polygon, const std::string& where = "room");

Rect bounds(const std::vector<Rect>& parts);
double area(const std::vector<Rect>& parts);
Vector2 centroid(const std::vector<Rect>& parts);  // of the area
// Whether p lies in some part, `margin` inside its sides (a negative margin widens them).
bool contains(const std::vector<Rect>& parts, const Vector2& p, double margin = 0);
// The index of the part p lies in, -1 when none.
int partAt(const std::vector<Rect>& parts, const Vector2& p);

// Where two rectangles touch: a segment of positive length on a common side line, or none.
struct SharedSide {
  bool exists = false;
  bool along_x = true;    // on the line y = coordinate
  double coordinate = 0;  // y (along_x) or x of the line
  double begin = 0, end = 0;
  double length() const { return end - begin; }
};
SharedSide sharedSide(const Rect& a, const Rect& b);
// The longest wall two unions share (collinear touching pieces count as one wall; ties: the first line in order), or
// none.
SharedSide sharedSide(const std::vector<Rect>& a, const std::vector<Rect>& b);

}  // namespace strata::sim
