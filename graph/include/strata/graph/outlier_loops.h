// Wrong loop closures added to a pose graph, the way place recognition makes them, for testing and benchmarking
// robust back ends (bench/robust, the GNC tests).
//
// Random outliers join two poses drawn uniformly (never consecutive ids) with a uniformly random rotation and a
// translation uniform in a ball as large as the trajectory (its RMS distance from its centroid). Perceptual
// aliasing gives groups instead: the stretch of poses a..a+g-1 is taken for the stretch b..b+g-1, each loop
// a+i -> b+i measured as if stretch a had been moved rigidly onto stretch b (a random offset of up to 1 m and
// 0.3 rad apart), so the loops of a group agree with one another and with the odometry, and only the rest of the
// map contradicts them. Each outlier takes the information matrix of a true loop closure drawn at random, so its
// covariance does not give it away.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "strata/core/random.h"
#include "strata/graph/pose_graph.h"
#include "strata/graph/pose_graph_initialization.h"

namespace strata {

struct OutlierLoopOptions {
  double fraction = 0.1;  // of the loop closures once the outliers are added, in [0, 1)
  int group_size = 1;     // 1: independent random outliers; g > 1: groups of g mutually consistent ones
  std::uint64_t seed = 1;
};

template <class PoseT>
struct CorruptedPoseGraph {
  PoseGraph<PoseT> graph;             // the input's edges first, then the outliers
  std::vector<std::size_t> outliers;  // indices of the added edges in graph.edges, ascending
};

// A random outlier's relative pose: a uniformly random rotation, a translation uniform in the ball of `radius`.
template <class PoseT>
PoseT randomPose(Rng& rng, double radius);

// Loop closures: edges whose ends are not consecutive ids.
template <class PoseT>
std::size_t countLoopClosures(const PoseGraph<PoseT>& graph);

// `reference` (poses of every id, normally the outlier-free optimum) places the groups. Throws InvalidArgument for
// a fraction outside [0, 1), a group size below 1, or a graph with fewer than group_size + 3 poses.
template <class PoseT>
CorruptedPoseGraph<PoseT> addOutlierLoops(const PoseGraph<PoseT>& graph, const PoseEstimates<PoseT>& reference,
                                          const OutlierLoopOptions& options);

}  // namespace strata
