#include "loop_layer.h"

#include "extent.h"
#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/information.h"

namespace strata {

LoopLayer::LoopLayer(const LoopLayerOptions& options, FactorGraph& graph) : options_(options), graph_(graph) {}

LoopLayer::~LoopLayer() = default;

std::optional<MapLoop> LoopLayer::detect(const KeyframeInput& input, const std::vector<PlaneObservation>& observed,
                                         int first_moving, const std::vector<double>& dynamic_probability) {
  if (!options_.vocabulary || !input.camera) return std::nullopt;
  if (!closer_) {
    closer_ = std::make_unique<LoopCloser>(*options_.vocabulary, input.camera->camera, input.camera->T_body_camera,
                                           options_.closer);
  }
  std::vector<PlaneMeasurement> planes;
  for (const PlaneObservation& obs : observed) {
    if (detail::secondLargestSide(obs.extent_min, obs.extent_max) < options_.closer.plane_min_extent) continue;
    planes.push_back({obs.plane.transformedBy(input.T_body_lidar), obs.information});
  }
  return closer_->addKeyframe(
      input.camera->features, std::move(planes), [this](int i) { return graph_.pose3(X(static_cast<std::size_t>(i))); },
      first_moving, dynamic_probability);
}

void LoopLayer::check(std::size_t k, const KeyframeInput& input) const {
  if (!options_.vocabulary) return;
  if (!input.camera && closer_)
    throw InvalidArgument("Mapper: a keyframe without camera features after keyframes with them");
  if (input.camera && !closer_ && k > 0) {
    throw InvalidArgument("Mapper: camera features must come with every keyframe from the first on");
  }
}

void LoopLayer::add(const MapLoop& loop) {
  auto factor = std::make_shared<BetweenFactorSE3>(X(loop.match), X(loop.query), loop.T_match_query,
                                                   betweenInformationFromTangent(loop.information));
  if (options_.loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.loss_scale));
  graph_.add(factor);
  loops_.push_back(loop);
}

void LoopLayer::posesChanged() {
  if (closer_) closer_->posesChanged();
}

}  // namespace strata
