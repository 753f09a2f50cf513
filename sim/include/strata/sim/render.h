// Top-down floor plans of a simulated building, one PNG per floor, for people to look at: rooms (named), walls
// with their door openings, stairs, objects by class, people's walks and the robot's keyframes.
#pragma once

#include <string>
#include <vector>

#include "strata/sim/simulator.h"

namespace strata::sim {

// Writes DIR/floor_<k>.png for every floor and returns their paths; throws IoError.
std::vector<std::string> renderFloorPlans(const Simulation& simulation, const std::string& directory);

// Writes an image (cairo's RGB24 layout: 32 bits per pixel, `stride` bytes per row) as a PNG file, atomically
// (core/atomic_file.h): a reader, or a process killed while it writes, never leaves a torn file. Throws IoError.
void writePngAtomically(const std::string& path, const unsigned char* pixels, int width, int height, int stride);

}  // namespace strata::sim
