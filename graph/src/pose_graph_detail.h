// Internal: small pieces the pose-graph optimizer and its robust variant share.
#pragma once

#include <memory>
#include <type_traits>

#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/information.h"
#include "strata/graph/pose_graph.h"

namespace strata::detail {

// A pose variable of the factor graph, as the pose graph's pose type.
template <class PoseT>
PoseT readPose(const FactorGraph& g, Key key) {
  if constexpr (std::is_same_v<PoseT, SE3>) {
    return g.pose3(key);
  } else {
    return g.pose2(key);
  }
}

// The edge's information, replaced by the nearest positive definite matrix when it is not positive definite.
template <class PoseT>
typename PoseGraph<PoseT>::Information repairedInformation(const typename PoseGraph<PoseT>::Edge& e) {
  if (isPositiveDefinite(e.information)) return e.information;
  return nearestPositiveDefinite(e.information);
}

// The edge's factor in the objective (keys X(from), X(to)), its weight scaled by `scale`, with `loss`.
template <class PoseT>
std::shared_ptr<const Factor> edgeFactor(const typename PoseGraph<PoseT>::Edge& e, bool sesync,
                                         const SeSyncWeights& w, double scale = 1.0,
                                         const RobustLoss& loss = RobustLoss::none()) {
  using Chordal = std::conditional_t<std::is_same_v<PoseT, SE3>, ChordalBetweenFactorSE3, ChordalBetweenFactorSE2>;
  using Between = std::conditional_t<std::is_same_v<PoseT, SE3>, BetweenFactorSE3, BetweenFactorSE2>;
  using Information = typename PoseGraph<PoseT>::Information;
  std::shared_ptr<Factor> f;
  if (sesync) {
    f = std::make_shared<Chordal>(X(e.from), X(e.to), e.measurement, scale * w.kappa, scale * w.tau);
  } else {
    f = std::make_shared<Between>(X(e.from), X(e.to), e.measurement, Information(scale * repairedInformation<PoseT>(e)));
  }
  f->setLoss(loss);
  return f;
}

}  // namespace strata::detail
