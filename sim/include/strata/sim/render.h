// Top-down floor plans of a simulated building, one PNG per floor, for people to look at: rooms (named), walls
// with their door openings, stairs, objects by class, people's walks and the robot's keyframes.
#pragma once

#include <string>
#include <vector>

#include "strata/sim/simulator.h"

namespace strata::sim {

// Writes DIR/floor_<k>.png for every floor and returns their paths; throws IoError.
std::vector<std::string> renderFloorPlans(const Simulation& simulation, const std::string& directory);

}  // namespace strata::sim
