// Internal: a Strata Factor seen by Ceres as a cost function, the Pose3 manifold it needs, and the problem set-up
// and solve that Optimizer and LocalOptimizer share.
#pragma once

#include <memory>
#include <unordered_set>

#include <ceres/ceres.h>

#include "strata/graph/factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"

namespace strata::detail {

// Parameter blocks are the ambient parameters; the factor's tangent Jacobian is written into the first
// tangentSize() columns of Ceres' ambient Jacobian, with zeros elsewhere. Together with a manifold whose
// PlusJacobian is [I; 0] this gives Ceres exactly the tangent Jacobian, without the extra chain-rule product.
class FactorCostFunction final : public ceres::CostFunction {
 public:
  static constexpr int kMaxVariables = 16;
  explicit FactorCostFunction(std::shared_ptr<const Factor> factor);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;
  // A factor on the same variables with the same residual size (FactorGraph::replace), between solves.
  void setFactor(std::shared_ptr<const Factor> factor) { factor_ = std::move(factor); }

 private:
  std::shared_ptr<const Factor> factor_;
  bool lifted_ = false;  // some variable has ambient size != tangent size
};

// A variable type's retraction (variable.h) with the lifted PlusJacobian [I; 0].
class LiftedManifold final : public ceres::Manifold {
 public:
  explicit LiftedManifold(VariableType type) : type_(type) {}
  int AmbientSize() const override { return ambientSize(type_); }
  int TangentSize() const override { return tangentSize(type_); }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool RightMultiplyByPlusJacobian(const double* x, int num_rows, const double* ambient_matrix,
                                   double* tangent_matrix) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  VariableType type_;
};

// Shared, stateless manifold instance for a variable type (null for Euclidean types).
ceres::Manifold* manifoldFor(VariableType type);
// A new Ceres loss for a RobustLoss (null for None); the caller takes ownership.
ceres::LossFunction* makeLoss(const RobustLoss& loss);

// The problem options every Strata problem uses: it owns the cost and loss functions, the manifolds are shared.
ceres::Problem::Options problemOptions();

// Adds the graph's factor to the problem as a residual block, first adding the parameter block of each of its
// variables that `in_problem` does not hold yet (and recording it there). Returns the residual block and, in
// *cost (when given), its cost function, owned by the problem.
ceres::ResidualBlockId addFactor(ceres::Problem& problem, FactorGraph& graph,
                                 const std::shared_ptr<const Factor>& factor, std::unordered_set<Key>& in_problem,
                                 FactorCostFunction** cost = nullptr);

// Levenberg-Marquardt on the problem with `options` (linear solver, tolerances, iterations, threads, progress and
// Ceres' log), summarized as Strata reports it: costs as the graph's objective, twice Ceres' cost.
OptimizationSummary solve(ceres::Problem& problem, const OptimizerOptions& options);

}  // namespace strata::detail
