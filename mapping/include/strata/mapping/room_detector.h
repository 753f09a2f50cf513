// Rooms from the wall planes of one floor (after S-Graphs): two pairs of opposite walls that face each other,
// bound free space between them, and have no other wall of the same orientation in between, make a room; its
// footprint is the rectangle the four planes cut out. A pair facing each other over a long stretch is a corridor.
#pragma once

#include <vector>

#include "strata/mapping/map_types.h"

namespace strata {

struct RoomDetectorOptions {
  double min_width = 1.5;       // [m] between opposite walls
  double max_width = 40;        // [m]
  double parallel_deg = 5;      // opposite walls within this of antiparallel; pairs within it of perpendicular
  double overlap_margin = 0.3;  // [m] a wall must span the room's side to within this
  double corridor_ratio = 3.0;  // a pair facing each other over this many times its gap is a corridor
};

struct DetectedRoom {
  int floor = -1;
  bool corridor = false;           // two walls (a corridor), else four (a room)
  std::vector<int> walls;          // indices into the planes given: the pair along one axis, then the other
  std::vector<Vector2> footprint;  // counter-clockwise, world x-y
  Vector2 center = Vector2::Zero();
  double width = 0, depth = 0;
};

// Where the robot went on one floor, in order (x-y of consecutive keyframes): free space, evidence that no wall
// stands across a line the path crossed.
struct RobotPath {
  int floor = -1;
  std::vector<Vector2> points;
};

// `planes` as from Mapper::planes(); only walls are used. Rooms are returned floor by floor, in a deterministic
// order; a candidate is dropped when another parallel wall cuts into it (so only the smallest rectangles remain).
// A wall that seems to cross a corridor does not split it where the robot walked through that line.
std::vector<DetectedRoom> detectRooms(const std::vector<MapPlane>& planes, const RoomDetectorOptions& options = {},
                                      const std::vector<RobotPath>& paths = {});

}  // namespace strata
