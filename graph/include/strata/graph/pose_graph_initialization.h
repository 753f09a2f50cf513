// Initial estimates for pose-graph optimization.
//
// Chordal (Carlone et al., ICRA 2015; SE-Sync's initializer): relax the rotations to arbitrary d x d matrices,
// minimize sum kappa_ij |R_j - R_i R~_ij|_F^2 by linear least squares with the anchor's rotation fixed, project
// each result onto SO(d); then, with rotations fixed, minimize sum tau_ij |t_j - t_i - R_i t~_ij|^2.
// Odometry: compose the measurements along a breadth-first spanning tree from the anchor.
// Both throw InvalidArgument when some pose cannot be reached from the anchor through the edges.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "strata/graph/information.h"
#include "strata/graph/pose_graph.h"

namespace strata {

template <class PoseT>
using PoseEstimates = std::map<std::uint64_t, PoseT>;

// weights[k] are the kappa/tau of graph.edges[k]; all must be positive.
template <class PoseT>
PoseEstimates<PoseT> chordalInitialization(const PoseGraph<PoseT>& graph, const std::vector<SeSyncWeights>& weights,
                                           std::uint64_t anchor, const PoseT& anchor_pose);

template <class PoseT>
PoseEstimates<PoseT> odometryInitialization(const PoseGraph<PoseT>& graph, std::uint64_t anchor,
                                            const PoseT& anchor_pose);

}  // namespace strata
