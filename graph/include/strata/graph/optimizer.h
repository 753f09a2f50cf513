// Optimizer: Levenberg-Marquardt over a FactorGraph through Ceres (sparse normal Cholesky on SuiteSparse).
//
// One ceres::Problem stays alive as the graph grows: each optimize() adds the factors appended since the last
// call, so a mapper can optimize after every keyframe without rebuilding. Costs are reported as the graph's
// objective, sum rho(|r|^2), which is twice Ceres' own cost.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "strata/graph/factor_graph.h"

namespace strata {

struct IterationProgress {
  int iteration = 0;
  double cost = 0;  // the graph objective after this iteration
  double seconds = 0;
};

struct OptimizerOptions {
  int max_iterations = 100;
  // Relative decrease of the cost, maximum-norm of the projected gradient, and relative step size below
  // which the solver stops (Ceres' three convergence tests; these are Ceres' defaults).
  double function_tolerance = 1e-6;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  // Stops too once a successful iteration lowers the objective (sum rho(|r|^2)) by less than this (0: never). Robust
  // losses make Ceres' steps those of iteratively reweighted least squares, which close in on the optimum at a
  // constant rate; on a map of 10^5 measurements the relative test then waits for changes far below what the
  // measurements can tell apart.
  double objective_tolerance = 0;
  // Levenberg-Marquardt's damping starts at 1 / radius (on Jacobi-scaled columns). Ceres' default, 1e4, is
  // cautious; from a good initialization (chordal, for pose graphs) a large radius starts near Gauss-Newton
  // and saves the iterations LM would spend opening up the damping on the graph's flat modes.
  double initial_trust_region_radius = 1e4;
  // How each step's linear system is solved: sparse Cholesky of the normal equations (any graph), or the
  // Schur complement with the points eliminated first (Ceres finds the elimination order) and the rest dense
  // (bundle adjustments of a few poses and many points) or sparse (a map: many poses, many landmarks).
  enum class LinearSolver { SparseNormalCholesky, DenseSchur, SparseSchur };
  LinearSolver linear_solver = LinearSolver::SparseNormalCholesky;
  int num_threads = 0;   // 0: one per hardware thread (the Schur solvers run on one, to be deterministic)
  bool verbose = false;  // Ceres' per-iteration log and full report on stdout
  // Called after every iteration (for progress displays); must not change the graph.
  std::function<void(const IterationProgress&)> progress;
};

struct OptimizationSummary {
  int iterations = 0;
  double initial_cost = 0;
  double final_cost = 0;
  double seconds = 0;
  std::string termination;  // Ceres' termination type, e.g. CONVERGENCE, NO_CONVERGENCE
  std::string message;      // Ceres' explanation of why it stopped
  bool converged = false;

  std::string toString() const;
};

class Optimizer {
 public:
  explicit Optimizer(FactorGraph& graph, OptimizerOptions options = {});
  ~Optimizer();
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  OptimizationSummary optimize();
  // Brings the problem up to the graph's changes without solving, so that a mapper can spread the cost of adding
  // factors over its keyframes instead of paying it all at its first optimize().
  void update();
  // The covariance of a variable's tangent increment at the current values (the inverse of the Gauss-Newton
  // Hessian, marginalized over every other variable, constants held), after optimize(). Nothing when the problem
  // is rank deficient there or the variable is constant or not in the problem. Ceres' covariance (SuiteSparse's
  // QR) may differ in the last bits between runs; the loop closer computes its own for bit-for-bit repeatability.
  std::optional<MatrixX> marginalCovariance(Key key);
  const OptimizerOptions& options() const;
  void setOptions(const OptimizerOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace strata
