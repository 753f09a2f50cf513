// What the viewer overlays of a simulator's ground truth (io/scene_graph_viewer.h): rooms at their floor's
// elevation, objects named by the simulator's classes, the true trajectory.
#pragma once

#include "strata/io/scene_graph_viewer.h"
#include "strata/sim/dataset.h"

namespace strata::cli {

ViewerTruth viewerTruth(const sim::GroundTruth& truth);

}  // namespace strata::cli
