// Internal: small pieces the pose-graph optimizer and its robust variant share.
#pragma once

#include <type_traits>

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

}  // namespace strata::detail
