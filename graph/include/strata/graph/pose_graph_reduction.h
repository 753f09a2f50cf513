// A pose graph reduced to the poses its loop closures touch: every run of odometry poses that no loop closure
// touches becomes one edge, the run's composed measurement with its covariance propagated to first order. A chain of
// poses that only odometry constrains can always meet that odometry exactly, so the reduced graph has the same
// optimum at the poses it keeps, up to the linearization of the covariance: what a robust back end decides about
// the loops it decides on a graph whose size is the loops', not the trajectory's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "strata/graph/pose_graph.h"

namespace strata {

// An odometry run from pose `from` to pose `to` (from < to) composed: the measurement X_from^-1 X_to and the
// covariance of its right perturbation T Exp([rho; phi]) (tangent order [translation, rotation]).
struct ComposedOdometry {
  SE3 measurement;
  Matrix6 covariance = Matrix6::Zero();
};

// The odometry run composed. `chain` holds the edges k -> k + 1 (chain[k] from k to k + 1, PoseGraph's information
// convention); InvalidArgument unless from < to <= chain.size().
ComposedOdometry composeOdometry(const std::vector<PoseGraph3D::Edge>& chain, std::size_t from, std::size_t to);

struct ReducedPoseGraph {
  // Poses renumbered 0 .. m - 1 in trajectory order; the composed runs first (edge i from i to i + 1), then the loop
  // closures in the input's order. No loop closure joins consecutive poses, so PoseGraph::isLoopClosure still
  // tells the two kinds apart.
  PoseGraph3D graph;
  std::vector<std::uint64_t> original_id;  // per reduced pose, its id in the input
  std::vector<std::size_t> original_edge;  // per reduced loop closure (in order), its index in the input's edges
};

// The graph reduced. Its poses must be 0 .. n, with exactly one odometry edge k -> k + 1 for each k (any order
// among the edges); every other edge is a loop closure. Kept: the first and last poses, the fixed ones, both ends
// of every loop closure and, where no other kept pose lies strictly between a loop's ends, the pose halfway. The
// kept poses' estimates are copied. InvalidArgument when the odometry is not such a chain.
ReducedPoseGraph reduceOdometryChains(const PoseGraph3D& graph);

}  // namespace strata
