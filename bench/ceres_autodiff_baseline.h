// The peer in bench/pgo: the same chi2 objective written the way Ceres' own pose_graph_2d/3d examples do it
// (automatic differentiation, EigenQuaternionManifold / angle normalization, Ceres' default solver options),
// from the same initialization. It measures what Strata's analytic factors, SE(3) retraction and options buy.
#pragma once

#include "strata/graph/pose_graph.h"
#include "strata/graph/pose_graph_initialization.h"

namespace strata::bench {

struct BaselineResult {
  double chi2 = 0;
  int iterations = 0;
  double solve_seconds = 0;
  bool converged = false;
};

BaselineResult solveWithCeresAutodiff(const PoseGraph2D& graph, PoseEstimates<Pose2> initial, int threads);
BaselineResult solveWithCeresAutodiff(const PoseGraph3D& graph, PoseEstimates<SE3> initial, int threads);

}  // namespace strata::bench
