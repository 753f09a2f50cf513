// Generated floor plans (LayoutSpec): rooms and doors of one floor in one of the LayoutStyles, closets carved out
// of rooms, and the stairwell's place kept free at the east end above the corridor band.
#pragma once

#include <string>
#include <vector>

#include "strata/core/random.h"
#include "strata/sim/scene.h"

namespace strata::sim {

struct FloorLayout {
  std::vector<RoomSpec> rooms;  // the stairwell, when there is one, comes last
  std::vector<DoorSpec> doors;
};

struct FloorPlanContext {
  int floor = 0;
  bool with_stairs = false;
  double stair_length = 0;  // along x; the stairwell spans the upper row's depth
  double wall = 0.15;       // wall thickness
  double door_width = 0.9;
};

// Throws InvalidArgument naming floors[k].generate when the spec cannot be laid out (rooms that cannot fill the
// length, a building too short for its stairwell).
FloorLayout generateFloor(const LayoutSpec& spec, const FloorPlanContext& context, Rng& rng);

}  // namespace strata::sim
