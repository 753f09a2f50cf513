// Internal: a Strata Factor seen by Ceres as a cost function, and the Pose3 manifold it needs.
#pragma once

#include <functional>
#include <memory>

#include <ceres/ceres.h>

#include "strata/graph/factor.h"
#include "strata/graph/optimizer.h"

namespace strata::detail {

// Parameter blocks are the ambient parameters; the factor's tangent Jacobian is written into the first
// tangentSize() columns of Ceres' ambient Jacobian, with zeros elsewhere. Together with a manifold whose
// PlusJacobian is [I; 0] this gives Ceres exactly the tangent Jacobian, without the extra chain-rule product.
class FactorCostFunction final : public ceres::CostFunction {
 public:
  static constexpr int kMaxVariables = 8;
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

// OptimizerOptions::progress after every Ceres iteration.
class ProgressCallback final : public ceres::IterationCallback {
 public:
  explicit ProgressCallback(const std::function<void(const IterationProgress&)>& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    f_({s.iteration, 2.0 * s.cost, s.cumulative_time_in_seconds});
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(const IterationProgress&)>& f_;
};

// Ceres' options for a problem of Strata factors: Levenberg-Marquardt with sparse normal Cholesky (SuiteSparse),
// the tolerances, iterations and threads of `options`.
ceres::Solver::Options solverOptions(const OptimizerOptions& options);
// Ceres' summary as Strata reports it (costs as the graph's objective: twice Ceres' cost).
OptimizationSummary summaryOf(const ceres::Solver::Summary& summary);
// The problem options every Strata problem uses: it owns the cost and loss functions, the manifolds are shared.
ceres::Problem::Options problemOptions();

}  // namespace strata::detail
