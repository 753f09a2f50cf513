// The mapper's landmark layer: the loop closer's feature tracks, triangulated once seen from enough keyframes,
// become Point3 landmarks with a ReprojectionFactor per view, weighted by how likely the track is on something
// that moves.
#include <algorithm>

#include "strata/graph/reprojection_factor.h"
#include "strata/mapping/mapper.h"
#include "strata/place/triangulation.h"
#include "strata/semantics/semantic_weight.h"

namespace strata {

void Mapper::addLandmarks() {
  const std::size_t k = keyframes_ - 1;
  landmarks_seen_.emplace_back();
  if (!options_.landmarks || !loop_closer_) return;
  const FeatureTracks& tracks = loop_closer_->tracks();
  const PinholeCamera& intrinsics = loop_closer_->camera();
  const SE3& T_bc = loop_closer_->bodyToCamera();
  // A view is added when the landmark projects into it near the feature (a track can jump to another point; a
  // view behind the camera cannot be evaluated at all, which would stop the solver).
  const auto observe = [&](int track, std::size_t keyframe, int feature, double weight) {
    const Key key = L(static_cast<std::uint64_t>(track));
    MapLandmark& landmark = landmarks_[track];
    const Vector2& pixel = loop_closer_->frame(static_cast<int>(keyframe)).keypoints.at(static_cast<std::size_t>(feature));
    auto f = std::make_shared<ReprojectionFactor>(X(keyframe), key, pixel, intrinsics, T_bc, options_.landmark_pixel_sigma,
                                                  weight);
    if (!(f->pixels(factorSquaredError(graph_, *f)) <= options_.landmark_max_reprojection)) return;  // also behind
    if (options_.landmark_loss_scale > 0) f->setLoss(RobustLoss::huber(options_.landmark_loss_scale));
    const FactorId id = graph_.add(f);
    landmark.views.emplace_back(id, std::move(f));
    landmarks_seen_[keyframe].push_back(track);
    landmark.last_seen = std::max(landmark.last_seen, keyframe);
    graph_.setConstant(key, false);
  };
  const std::vector<int>& here = tracks.tracksIn(static_cast<int>(k));
  for (std::size_t feature = 0; feature < here.size(); ++feature) {
    const int track = here[feature];
    const double weight = semanticWeight(tracks.dynamicProbability(track));
    const auto known = landmarks_.find(track);
    if (known != landmarks_.end()) {
      // This view may have shown the point on a person: the earlier views weigh as little from now on (all of a
      // landmark's views share one weight).
      auto& earlier = known->second.views;
      if (!earlier.empty() && earlier.front().second->weight() != weight) {
        for (auto& [id, view] : earlier) {
          view = view->withWeight(weight);
          graph_.replace(id, view);
        }
      }
      observe(track, k, static_cast<int>(feature), weight);
      continue;
    }
    const std::vector<FeatureTracks::Observation>& views = tracks.observations(track);
    if (static_cast<int>(views.size()) < options_.landmark_min_views) continue;
    std::vector<SE3> poses;
    std::vector<Vector2> pixels;
    for (const FeatureTracks::Observation& o : views) {
      poses.push_back(pose(static_cast<std::size_t>(o.keyframe)) * T_bc);
      pixels.push_back(loop_closer_->frame(o.keyframe).keypoints.at(static_cast<std::size_t>(o.feature)));
    }
    const std::optional<TriangulatedPoint> point = triangulatePoint(poses, pixels, intrinsics, options_.loops.triangulation);
    if (!point || static_cast<int>(point->inliers.size()) < options_.landmark_min_views) continue;
    graph_.addPoint3(L(static_cast<std::uint64_t>(track)), point->position);
    for (int i : point->inliers) observe(track, static_cast<std::size_t>(views[i].keyframe), views[i].feature, weight);
  }
}

}  // namespace strata
