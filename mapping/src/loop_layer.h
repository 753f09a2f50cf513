// The mapper's loop layer: each keyframe's camera features (and its scan's large planes) to the loop closer, and
// each verified loop into the graph as a BetweenFactorSE3.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/mapping/keyframe_input.h"
#include "strata/mapping/loop_closer.h"
#include "strata/mapping/mapper_options.h"

namespace strata {

class LoopLayer {
 public:
  LoopLayer(const LoopLayerOptions& options, FactorGraph& graph);
  ~LoopLayer();

  // Throws InvalidArgument when keyframe k cannot go to the closer: with a vocabulary, camera features must come
  // with every keyframe from the first on.
  void check(std::size_t k, const KeyframeInput& input) const;
  // The next keyframe (checked) to the closer: the loop it closes, if one is verified. Keyframes before first_moving
  // keep their poses until posesChanged(); dynamic_probability is the features' evidence of moving (may be empty).
  std::optional<MapLoop> detect(const KeyframeInput& input, const std::vector<PlaneObservation>& observed,
                                int first_moving, const std::vector<double>& dynamic_probability);
  void add(const MapLoop& loop);
  // Every pose may have moved (a global optimization).
  void posesChanged();

  const LoopCloser* closer() const { return closer_.get(); }
  const std::vector<MapLoop>& loops() const { return loops_; }

 private:
  LoopLayerOptions options_;
  FactorGraph& graph_;
  std::unique_ptr<LoopCloser> closer_;  // made at the first keyframe with camera features
  std::vector<MapLoop> loops_;
};

}  // namespace strata
