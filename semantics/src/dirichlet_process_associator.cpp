#include "strata/semantics/dirichlet_process_associator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "object_clusters.h"
#include "strata/core/errors.h"

namespace strata {

DirichletProcessAssociator::DirichletProcessAssociator(int classes, DirichletProcessOptions options)
    : options_(options), rng_(options.seed) {
  if (!(options.alpha > 0) || !(options.new_object_spread > 0)) {
    throw InvalidArgument("DirichletProcessAssociator: alpha and new_object_spread must be positive");
  }
  clusters_ = std::make_unique<detail::ObjectClusters>(classes, options.class_prior);
}

DirichletProcessAssociator::~DirichletProcessAssociator() = default;

int DirichletProcessAssociator::add(const ObjectDetection& detection) {
  const int i = clusters_->append(detection);
  return clusters_->assign(i, choose(i, true));
}

int DirichletProcessAssociator::choose(int i, bool most_probable) {
  const int keyframe = clusters_->detection(i).keyframe;
  std::vector<int> ids{-1};
  std::vector<double> log_p{std::log(options_.alpha) +
                            clusters_->newObjectLogLikelihood(i, options_.new_object_spread)};
  for (int id : clusters_->objectsNear(i, options_.candidate_radius)) {
    if (clusters_->seenIn(id, keyframe)) continue;
    const detail::ObjectClusters::Fit fit = clusters_->fit(i, id);
    if (fit.mahalanobis2 > options_.candidate_chi2) continue;
    ids.push_back(id);
    log_p.push_back(std::log(static_cast<double>(clusters_->size(id))) + fit.log_likelihood);
  }
  const auto best = std::max_element(log_p.begin(), log_p.end());
  if (most_probable) return ids[static_cast<std::size_t>(best - log_p.begin())];
  double total = 0;
  for (double& l : log_p) total += (l = std::exp(l - *best));
  double u = rng_.uniform() * total;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if ((u -= log_p[k]) < 0) return ids[k];
  }
  return ids.back();
}

std::vector<int> DirichletProcessAssociator::refine(const std::vector<ObjectDetection>& detections,
                                                    bool every_keyframe) {
  clusters_->update(detections);
  int newest = std::numeric_limits<int>::min();
  for (const ObjectDetection& d : detections) newest = std::max(newest, d.keyframe);
  std::vector<int> window, before;
  for (int i = 0; i < clusters_->detections(); ++i) {
    if (every_keyframe || clusters_->detection(i).keyframe > newest - options_.window_keyframes) {
      window.push_back(i);
      before.push_back(clusters_->objectOf(i));
    }
  }
  for (int sweep = 0; sweep <= options_.sampling_sweeps; ++sweep) {
    for (int i : window) {
      const int old = clusters_->objectOf(i);
      clusters_->unassign(i);
      const bool gone = !clusters_->exists(old);
      int chosen = choose(i, sweep == options_.sampling_sweeps);
      if (chosen < 0 && gone) chosen = old;  // a detection alone stays its own object, under the same id
      clusters_->assign(i, chosen);
    }
  }
  std::vector<int> changed;
  for (std::size_t k = 0; k < window.size(); ++k) {
    if (clusters_->objectOf(window[k]) != before[k]) changed.push_back(window[k]);
  }
  return changed;
}

int DirichletProcessAssociator::objectOf(int detection) const { return clusters_->objectOf(detection); }

std::vector<ObjectBelief> DirichletProcessAssociator::objects() const {
  std::vector<ObjectBelief> out;
  for (int id : clusters_->objectIds()) out.push_back(clusters_->belief(id));
  return out;
}

}  // namespace strata
