// The mapper's landmark layer: the loop closer's feature tracks, triangulated once seen from enough keyframes,
// become Point3 landmarks with a ReprojectionFactor per view, weighted by how likely the track is on something
// that moves.
#pragma once

#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "strata/graph/reprojection_factor.h"
#include "strata/graph/scene_graph.h"
#include "strata/mapping/loop_closer.h"
#include "strata/mapping/mapper_options.h"

namespace strata {

class LandmarkLayer {
 public:
  LandmarkLayer(const LandmarkLayerOptions& options, FactorGraph& graph);

  // Keyframe k's tracked features (the closer has seen keyframe k; null without loop closure) into landmarks and
  // their views.
  void addKeyframe(std::size_t k, const LoopCloser* closer);
  // Landmarks last seen by the keyframe just before `first` (which left the local window) are held from now on.
  void setActive(std::size_t first);
  void releaseAll();
  bool empty() const { return landmarks_.empty(); }

 private:
  struct MapLandmark {
    std::size_t last_seen = 0;  // the last keyframe observing it
    // One weight for all: semanticWeight of the track's dynamic probability.
    std::vector<std::pair<FactorId, std::shared_ptr<const ReprojectionFactor>>> views;
  };

  // A view of track's landmark from `keyframe`, if the landmark projects near its feature there.
  void observe(const LoopCloser& closer, int track, std::size_t keyframe, int feature, double weight);
  void reweigh(MapLandmark& landmark, double weight);
  void triangulate(const LoopCloser& closer, int track, double weight);

  LandmarkLayerOptions options_;
  FactorGraph& graph_;
  std::map<int, MapLandmark> landmarks_;  // per track with a landmark L(track)
  std::vector<std::vector<int>> seen_;    // per keyframe, the landmarks (tracks) it observes
};

}  // namespace strata
