// Pose-graph optimization end to end: weights, initialization, Gauss-Newton or Levenberg-Marquardt.
//
// Two objectives, both first-class (docs/factors.md has the math):
//   Chi2:   g2o's chi2 = sum e^T Omega e with g2o's error definitions (BetweenFactorSE2/SE3). Information
//           matrices that are not positive definite are replaced by nearestPositiveDefinite().
//   SeSync: SE-Sync's sum kappa |R_j - R_i R~|_F^2 + tau |t_j - t_i - R_i t~|^2 (ChordalBetweenFactorSE2/SE3),
//           kappa and tau exactly as seSyncWeights() derives them; non-positive weights are an error.
// Gauge: the fixed poses are held constant; with none, the anchor (lowest id) is.
#pragma once

#include <cstdint>
#include <string>

#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/pose_graph.h"
#include "strata/graph/pose_graph_initialization.h"

namespace strata {

enum class Objective { Chi2, SeSync };
enum class Initialization { Chordal, Odometry, File };
// GaussNewton: undamped steps on CHOLMOD (as g2o's Gauss-Newton), handing over to Levenberg-Marquardt when it fails
// to converge (pose_graph_gauss_newton.h says when); used without a loop loss, LM with one.
// LevenbergMarquardt: Ceres' LM throughout.
enum class PoseGraphSolver { GaussNewton, LevenbergMarquardt };

const char* toString(Objective objective);
const char* toString(Initialization initialization);
const char* toString(PoseGraphSolver solver);
// Throw InvalidArgument on an unknown name ("chi2", "sesync"; "chordal", "odometry", "file"; "gn", "lm").
Objective parseObjective(const std::string& name);
Initialization parseInitialization(const std::string& name);
PoseGraphSolver parsePoseGraphSolver(const std::string& name);

// Pose-graph defaults: near-Gauss-Newton start (initial radius 1e8); the solve stops when an iteration changes
// the cost by less than 1e-10 of itself (g2o's default gain is 1e-6), far below the 1e-6 used to compare with
// certified optima, and close enough to stationary that SE-Sync's certificate holds on every shared dataset.
OptimizerOptions poseGraphOptimizerOptions();

struct PoseGraphOptions {
  Objective objective = Objective::Chi2;
  Initialization initialization = Initialization::Chordal;
  PoseGraphSolver solver = PoseGraphSolver::GaussNewton;
  OptimizerOptions optimizer = poseGraphOptimizerOptions();
  RobustLoss loop_loss;  // on the loop closures (PoseGraph::isLoopClosure); none: plain least squares
};

template <class PoseT>
struct PoseGraphResult {
  PoseEstimates<PoseT> poses;
  OptimizationSummary summary;  // costs in the chosen objective
  double init_seconds = 0;
  double solve_seconds = 0;  // building the problem and solving it
  double chi2 = 0;           // both objectives at the final poses
  double sesync_cost = 0;    // NaN when some SE-Sync weight is not positive
};

// The pose held fixed for the gauge: the lowest fixed id, else the lowest pose id.
template <class PoseT>
std::uint64_t anchorPose(const PoseGraph<PoseT>& graph);

// Edge weights for an objective (Chi2 uses the repaired information); throws for SeSync when a weight is not
// positive, naming the edge's line.
template <class PoseT>
std::vector<SeSyncWeights> edgeWeights(const PoseGraph<PoseT>& graph, Objective objective);

template <class PoseT>
PoseEstimates<PoseT> initialPoses(const PoseGraph<PoseT>& graph, Initialization initialization, Objective objective);

// The factor graph of an objective over the given poses (keys X(id)), with the gauge poses constant and
// loop_loss on the loop closures.
template <class PoseT>
FactorGraph buildFactorGraph(const PoseGraph<PoseT>& graph, Objective objective, const PoseEstimates<PoseT>& poses,
                             const RobustLoss& loop_loss = RobustLoss::none());

// The objective's value at the given poses.
template <class PoseT>
double evaluateObjective(const PoseGraph<PoseT>& graph, Objective objective, const PoseEstimates<PoseT>& poses);

template <class PoseT>
PoseGraphResult<PoseT> optimizePoseGraph(const PoseGraph<PoseT>& graph, const PoseGraphOptions& options);

}  // namespace strata
