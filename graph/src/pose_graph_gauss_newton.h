// Internal: Gauss-Newton for pose graphs, as g2o runs it (undamped steps, CHOLMOD on the normal equations, one
// symbolic factorization for all iterations), with a guard that Levenberg-Marquardt does not need.
//
// Why not Ceres' Levenberg-Marquardt alone: from the chordal initialization the undamped step is already the right
// one, but LM's damping (even at 1e-8) slows the graph's flat directions, and on some graphs the first full step
// raises the cost before the next ones converge; LM refuses it and spends iterations opening up its trust region.
// Gauss-Newton takes the step. It gives up, leaving the best poses it reached, when the cost rises on too many
// iterations or settles above an earlier iterate's, the normal equations are not positive definite (a gauge left
// free, a disconnected graph) or a cost is not finite; the caller then hands the poses to LM.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <vector>

#include "strata/graph/factor.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/pose_graph.h"
#include "strata/graph/pose_graph_initialization.h"

namespace strata::detail {

struct GaussNewtonOptions {
  int max_iterations = 100;
  double function_tolerance = 1e-10;  // converged when an iteration lowers the cost by less than this of itself
  int max_cost_increases = 3;         // iterations that may raise the cost before Gauss-Newton gives up
  std::function<void(const IterationProgress&)> progress;
};

// Gauss-Newton over `factors` (factors[k] is the objective's factor of graph.edges[k], without a robust loss) from
// `poses`, which it overwrites with the best poses reached; the poses in `constant`, and poses no edge touches,
// stay as they are. summary.converged says whether the cost test was met; costs are the objective sum |r|^2.
template <class PoseT>
OptimizationSummary gaussNewtonPoseGraph(const PoseGraph<PoseT>& graph,
                                         const std::vector<std::shared_ptr<const Factor>>& factors,
                                         const std::set<std::uint64_t>& constant, PoseEstimates<PoseT>& poses,
                                         const GaussNewtonOptions& options);

}  // namespace strata::detail
