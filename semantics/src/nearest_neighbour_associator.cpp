#include "strata/semantics/nearest_neighbour_associator.h"

#include <algorithm>

#include "object_clusters.h"

namespace strata {

NearestNeighbourAssociator::NearestNeighbourAssociator(int classes, NearestNeighbourOptions options)
    : options_(options), clusters_(std::make_unique<detail::ObjectClusters>(classes, 1.0)) {}

NearestNeighbourAssociator::~NearestNeighbourAssociator() = default;

int NearestNeighbourAssociator::add(const ObjectDetection& detection) {
  const int i = clusters_->append(detection);
  const int label = mostLikelyClass(detection.probabilities);
  int nearest = -1;
  double best = options_.gate_chi2;
  for (int id : clusters_->objectsNear(i, options_.candidate_radius)) {
    if (clusters_->seenIn(id, detection.keyframe) || clusters_->belief(id).label() != label) continue;
    const double d2 = clusters_->mahalanobis2(i, id);
    if (d2 < best) {
      best = d2;
      nearest = id;
    }
  }
  return clusters_->assign(i, nearest);
}

std::vector<int> NearestNeighbourAssociator::refine(const std::vector<ObjectDetection>& detections, bool) {
  clusters_->update(detections);
  return {};
}

int NearestNeighbourAssociator::objectOf(int detection) const { return clusters_->objectOf(detection); }

std::vector<ObjectBelief> NearestNeighbourAssociator::objects() const {
  std::vector<ObjectBelief> out;
  for (int id : clusters_->objectIds()) out.push_back(clusters_->belief(id));
  return out;
}

}  // namespace strata
