// Pose-graph optimization that survives wrong loop closures: graduated non-convexity (GNC) with a truncated
// least-squares loss (Yang, Antonante, Tzoumas, Carlone, RA-L 2020). The suspect edges (the loop closures: edges
// between poses whose ids are not consecutive; optionally every edge) get weights in [0, 1]. GNC takes its first
// weights from the residuals of the unweighted chordal relaxation with the loss made convex (mu small) and sharpens
// it step by step (mu x mu_factor). While weights are fractional each step solves the weighted relaxation (global:
// no initial guess); once all are 0 or 1, each step refines locally until they stop changing; then a local search
// on the truncated least-squares cost re-admits rejected edges (chi2 objective): in batches by chi2, then, at the
// final threshold, through a graduation of their own from the final solution (robust_pose_graph.cpp says when).
// An edge whose chi2 (e^T Omega e at the solution) stays above the threshold ends with weight 0: rejected,
// reported, and left out of the final costs. With the automatic threshold, GNC runs again with the kept loops'
// outlier fence as the threshold (and again while the fence keeps falling) when the file's information is far more
// pessimistic than the residuals (robust_pose_graph.cpp). --init does not matter to GNC.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "strata/graph/pose_graph_optimizer.h"

namespace strata {

enum class RobustMethod { None, Huber, Cauchy, Dcs, Gnc };
const char* toString(RobustMethod method);
// "none", "huber", "cauchy", "dcs", "gnc"; InvalidArgument otherwise.
RobustMethod parseRobustMethod(const std::string& name);

struct GncOptions {
  bool all_edges_suspect = false;  // else the odometry (edges between consecutive ids) is trusted
  // An edge whose chi2 exceeds this is an outlier; 0: the chi-square distribution's 99% quantile for the edge's
  // degrees of freedom (11.34 in 2-D, 16.81 in 3-D).
  double inlier_chi2 = 0;
  double mu_factor = 1.4;  // how much sharper each step makes the loss
  int max_steps = 1000;    // GNC steps (each one weighted solve) before the weights are rounded
  // First a least-squares solve from the graph's own poses (all of them given; Gauss-Newton). When it leaves every
  // suspect edge within the threshold GNC would settle on (inlier_chi2, or automatically the chi-square quantile,
  // or the suspect edges' outlier fence where that is below half of it), the truncated least-squares cost there is
  // the least-squares cost: a solution with every edge an inlier, returned as GNC's (nothing rejected, no steps).
  // Else GNC runs as without it. For a graph whose loops were mostly judged before and whose poses are near its
  // optimum (an incremental validation), that is a few iterations instead of GNC's dozens of solves.
  bool least_squares_first = false;
};

template <class PoseT>
struct RobustPoseGraphResult {
  PoseGraphResult<PoseT> result;      // the poses; chi2 and sesync_cost over the kept edges only
  std::vector<std::size_t> suspect;   // indices into graph.edges
  std::vector<std::size_t> rejected;  // ascending; a subset of suspect
  int steps = 0;                      // GNC steps taken
  // The inlier threshold in the end: with the automatic one, the chi-square quantile or, when the loops kept by a
  // first run are far less noisy than the file's information says, their outlier fence (robust_pose_graph.cpp).
  double threshold = 0;
};

// Whether GNC treats the edge as suspect.
template <class PoseT>
bool isSuspect(const typename PoseGraph<PoseT>::Edge& edge, const GncOptions& options);

// The pose graph optimized with GNC over its suspect edges.
template <class PoseT>
RobustPoseGraphResult<PoseT> optimizePoseGraphGnc(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                                  const GncOptions& gnc = {});

// The pose graph optimized with `method`: None, plain least squares; Huber and Cauchy, that loss on the loop
// closures, at the chi-square 99% quantile's root; Dcs, dynamic covariance scaling on them with Agarwal et al.'s
// Phi = 1; Gnc, optimizePoseGraphGnc (`gnc` is read by Gnc alone). For the M-estimators, `suspect` is the loop
// closures and `rejected` those whose final weight (factor.h's RobustLoss::weight) is below one half.
template <class PoseT>
RobustPoseGraphResult<PoseT> optimizeRobustPoseGraph(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options,
                                                     RobustMethod method, const GncOptions& gnc = {});

// The graph without the edges listed (ascending indices into graph.edges, as RobustPoseGraphResult::rejected):
// what the kept edges' costs and SE-Sync's certificate are computed over.
template <class PoseT>
PoseGraph<PoseT> withoutEdges(const PoseGraph<PoseT>& graph, const std::vector<std::size_t>& removed);

// The truncated least-squares weight GNC gives an edge of this chi2 at this mu (Yang et al., eq. 14).
double gncTlsWeight(double chi2, double mu, double inlier_chi2);

}  // namespace strata
