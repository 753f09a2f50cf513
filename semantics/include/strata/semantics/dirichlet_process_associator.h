// Object data association with a Dirichlet-process prior (after Mu et al., "SLAM with objects using a
// nonparametric pose graph", IROS 2016): the number of objects is inferred, not fixed.
//
// The prior is a Chinese restaurant process of concentration alpha: a detection joins an object seen n times in
// proportion to n, a new object in proportion to alpha. The likelihood multiplies the position's (the object's
// fused position, its covariance plus the detection's) and the class's (the detection's class probabilities
// against the object's Dirichlet-categorical belief, relative to a uniform belief). A new object's position
// density is that of a Gaussian of spread new_object_spread around the detection: where an object might be
// before anything was seen of it.
//
// add() assigns each detection to its most probable object (or a new one). refine() then runs Gibbs sweeps over
// the detections of the most recent keyframes: each in turn is taken out and drawn again from its posterior given
// all the others, so objects merge and split as the evidence changes; a last sweep takes the most probable choice
// instead of a draw, so that the assignments it leaves are a mode, not a random sample. Deterministic for a seed.
#pragma once

#include <cstdint>
#include <memory>

#include "strata/core/random.h"
#include "strata/semantics/object_association.h"

namespace strata {
namespace detail {
class ObjectClusters;
}

struct DirichletProcessOptions {
  double alpha = 1.0;              // concentration: the prior weight of a new object against one detection
  double new_object_spread = 2.0;  // [m]
  // Dirichlet pseudo-count per class of a new object's class belief: small, so that a few detections decide what
  // an object is (a count of 1 per class would outweigh the first eight detections).
  double class_prior = 0.1;
  int window_keyframes = 60;  // refine() revisits the detections of this many recent keyframes
  int sampling_sweeps = 3;    // Gibbs sweeps with draws, then one that takes the most probable choice
  // Objects farther than candidate_radius [m], or than candidate_chi2 in squared Mahalanobis distance, are not
  // considered at all (their probability is nil next to a new object's).
  double candidate_radius = 3.0;
  double candidate_chi2 = 50;
  std::uint64_t seed = 1;
};

class DirichletProcessAssociator final : public ObjectAssociator {
 public:
  // Throws InvalidArgument unless classes >= 1, alpha > 0, new_object_spread > 0 and class_prior > 0.
  DirichletProcessAssociator(int classes, DirichletProcessOptions options = {});
  ~DirichletProcessAssociator() override;

  int add(const ObjectDetection& detection) override;
  std::vector<int> refine(const std::vector<ObjectDetection>& detections, bool every_keyframe = false) override;
  int objectOf(int detection) const override;
  std::vector<ObjectBelief> objects() const override;

 private:
  // The detection's object drawn from its posterior (most_probable: its mode); the detection is unassigned.
  int choose(int detection, bool most_probable);

  DirichletProcessOptions options_;
  std::unique_ptr<detail::ObjectClusters> clusters_;
  Rng rng_;
};

}  // namespace strata
