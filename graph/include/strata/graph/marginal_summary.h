// Summarizing part of a graph on a few of its poses: the variables that only the given factors constrain (the
// landmarks seen from a short stretch of keyframes, say) are eliminated at the graph's current values, and what
// those factors say about the poses is kept as one RelativePosesFactor (the Schur complement of their Gauss-Newton
// model, with its gradient). Where the poses move little relative to each other afterwards (a loop's correction bends a
// building's map over hundreds of keyframes, not within eight), a solve with the summary in place of the factors
// finds the poses the factors would have given, at a fraction of the cost: the eliminated variables are gone from
// every iteration.
//
// Each factor's robust loss enters as its weight at the current residual (RobustLoss::weight), as one step of
// iteratively reweighted least squares does.
#pragma once

#include <memory>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/graph/relative_poses_factor.h"

namespace strata {

// `poses` (Pose3 keys, poses[0] the anchor) are kept; every other key of `factors` is eliminated. Each factor may
// touch at most one eliminated variable, and an eliminated variable may have no factor outside `factors`. Factors
// that cannot be evaluated at the current values (a point behind a camera) are left out. Returns null when the
// factors constrain the poses relative to each other in no direction. Throws InvalidArgument when fewer than two poses
// are given, one is not a Pose3, a factor touches two eliminated variables, or an eliminated variable has a factor
// outside `factors`.
std::shared_ptr<RelativePosesFactor> summarizeOnPoses(const FactorGraph& graph, const std::vector<FactorId>& factors,
                                                      const std::vector<Key>& poses);

}  // namespace strata
