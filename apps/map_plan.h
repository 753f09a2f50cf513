// Floor plans of an estimated map, one PNG per floor: rooms, corridors and stairwells (their footprints from the
// optimized walls, labelled), wall planes at their observed extent, doors, and the estimated trajectory.
#pragma once

#include <string>
#include <vector>

#include "strata/graph/scene_graph.h"

namespace strata::cli {

// Writes DIR/map_floor_<i>.png for every floor of the scene graph and returns the paths; throws IoError.
std::vector<std::string> writeMapPlans(const SceneGraph& scene, const std::string& directory);

}  // namespace strata::cli
