// The mapper's floor layer (Full layers): which floor each keyframe is on (none on the stairs), a Scalar travel
// height per floor that its keyframes keep, and the floors' surfaces from the horizontal planes.
#pragma once

#include <vector>

#include "strata/graph/scene_graph.h"
#include "strata/mapping/map_types.h"
#include "strata/mapping/mapper_options.h"

namespace strata {

class FloorLayer {
 public:
  // Without tracking (Odometry and Planes layers) no keyframe is on a floor, and every node's home is the building.
  FloorLayer(const FloorLayerOptions& options, bool tracking, SceneGraph& scene);

  // Puts keyframe k (its pose already in the graph) on its floor, a new one if none is near; returns the floor,
  // -1 on the stairs or without tracking.
  int addKeyframe(std::size_t k);

  int floorOf(std::size_t k) const { return floor_of_.at(k); }
  bool onStairs(std::size_t k) const { return tracking_ && floor_of_.at(k) < 0; }
  // The floor of keyframe k or, on the stairs, of the last keyframe before it that was on one (-1 if none).
  int lastFloor(std::size_t k) const;
  // The floor's node, or the building for -1.
  Key home(int floor) const;
  std::size_t count() const { return floors_.size(); }
  Key key(int floor) const { return floors_.at(static_cast<std::size_t>(floor)).key; }
  double travelHeight(int floor) const;
  const FloorLayerOptions& options() const { return options_; }

  void releaseAll();
  // The floors with their current travel heights, and their surfaces from the map's classified planes.
  std::vector<MapFloor> floors(const std::vector<MapPlane>& planes) const;

 private:
  FloorLayerOptions options_;
  bool tracking_;
  SceneGraph& scene_;
  FactorGraph& graph_;
  std::vector<MapFloor> floors_;
  std::vector<int> floor_of_;  // per keyframe
};

}  // namespace strata
