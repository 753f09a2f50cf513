// The mapper's floor layer (Full layers): which floor each keyframe is on (none on the stairs), a Scalar travel
// height per floor that its keyframes keep, and the floors' surfaces from the horizontal planes.
#pragma once

#include <optional>
#include <vector>

#include "strata/graph/local_optimizer.h"
#include "strata/graph/scalar_measurements_factor.h"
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

  // Keyframe k is held constant from now on (it left the local window): its floor measurement joins its floor's
  // sum of held ones.
  void hold(std::size_t k);
  // For a local solve: each floor's measurements by held keyframes, replaced by their exact sum (kept up to date
  // by hold(), not rebuilt per call).
  const FactorSubstitution& heldMeasurements() const { return held_measurements_; }
  // Every keyframe may move (a global optimization): no measurement is held.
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
  std::vector<std::optional<FactorId>> measurement_;  // per keyframe, its KeyframeFloorFactor
  std::vector<ScalarMeasurementSum> held_;  // per floor, of its held keyframes' measurements
  FactorSubstitution held_measurements_;      // replaced in ascending order; `by` holds a floor's sum at by_slot_
  std::vector<int> by_slot_;                  // per floor, -1 while it has no held keyframe
};

}  // namespace strata
