#include "landmark_layer.h"

#include <algorithm>

#include "strata/place/triangulation.h"
#include "strata/semantics/semantic_weight.h"

namespace strata {

LandmarkLayer::LandmarkLayer(const LandmarkLayerOptions& options, FactorGraph& graph)
    : options_(options), graph_(graph) {}

void LandmarkLayer::addKeyframe(std::size_t k, const LoopCloser* closer) {
  seen_.emplace_back();
  if (!options_.enabled || !closer) return;
  const FeatureTracks& tracks = closer->tracks();
  const std::vector<int>& here = tracks.tracksIn(static_cast<int>(k));
  for (std::size_t feature = 0; feature < here.size(); ++feature) {
    const int track = here[feature];
    const double weight = semanticWeight(tracks.dynamicProbability(track));
    const auto known = landmarks_.find(track);
    if (known != landmarks_.end()) {
      reweigh(known->second, weight);
      observe(*closer, track, k, static_cast<int>(feature), weight);
    } else {
      triangulate(*closer, track, weight);
    }
  }
}

// This view may have shown the point on a person: the earlier views weigh as little from now on (all of a
// landmark's views share one weight). The graph is told, so that the optimizer sees the new factors.
void LandmarkLayer::reweigh(MapLandmark& landmark, double weight) {
  if (landmark.views.empty() || landmark.views.front().second->weight() == weight) return;
  for (auto& [id, view] : landmark.views) {
    view = view->withWeight(weight);
    graph_.replace(id, view);
  }
}

void LandmarkLayer::triangulate(const LoopCloser& closer, int track, double weight) {
  const std::vector<FeatureTracks::Observation>& views = closer.tracks().observations(track);
  if (static_cast<int>(views.size()) < options_.min_views) return;
  std::vector<SE3> poses;
  std::vector<Vector2> pixels;
  for (const FeatureTracks::Observation& o : views) {
    poses.push_back(graph_.pose3(X(static_cast<std::size_t>(o.keyframe))) * closer.bodyToCamera());
    pixels.push_back(closer.frame(o.keyframe).keypoints.at(static_cast<std::size_t>(o.feature)));
  }
  const std::optional<TriangulatedPoint> point =
      triangulatePoint(poses, pixels, closer.camera(), options_.triangulation);
  if (!point || static_cast<int>(point->inliers.size()) < options_.min_views) return;
  graph_.addPoint3(L(static_cast<std::uint64_t>(track)), point->position);
  for (int i : point->inliers)
    observe(closer, track, static_cast<std::size_t>(views[i].keyframe), views[i].feature, weight);
}

// A view is added when the landmark projects into it near the feature (a track can jump to another point; a view
// behind the camera cannot be evaluated at all, which would stop the solver).
void LandmarkLayer::observe(const LoopCloser& closer, int track, std::size_t keyframe, int feature, double weight) {
  const Key key = L(static_cast<std::uint64_t>(track));
  MapLandmark& landmark = landmarks_[track];
  const Vector2& pixel = closer.frame(static_cast<int>(keyframe)).keypoints.at(static_cast<std::size_t>(feature));
  auto f = std::make_shared<ReprojectionFactor>(X(keyframe), key, pixel, closer.camera(), closer.bodyToCamera(),
                                                options_.pixel_sigma, weight);
  if (!(f->pixels(factorSquaredError(graph_, *f)) <= options_.max_reprojection)) return;  // also behind the camera
  if (options_.loss_scale > 0) f->setLoss(RobustLoss::huber(options_.loss_scale));
  const FactorId id = graph_.add(f);
  landmark.views.emplace_back(id, std::move(f));
  seen_[keyframe].push_back(track);
  landmark.last_seen = std::max(landmark.last_seen, keyframe);
  graph_.setConstant(key, false);
}

void LandmarkLayer::setActive(std::size_t first) {
  if (first == 0) return;
  for (int t : seen_[first - 1]) {
    if (landmarks_.at(t).last_seen == first - 1) graph_.setConstant(L(static_cast<std::uint64_t>(t)));
  }
}

void LandmarkLayer::releaseAll() {
  for (const auto& [track, landmark] : landmarks_) graph_.setConstant(L(static_cast<std::uint64_t>(track)), false);
}

}  // namespace strata
