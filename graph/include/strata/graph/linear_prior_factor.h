// LinearPriorFactor: a Gaussian on one variable, the form in which a local solve keeps what the factors between that
// variable and held ones say about it.
//
// r = W d(x) + r0 with d(x) = localCoordinates(x0, x), the variable's tangent step from the point x0 where the
// factors were linearized; |r|^2 = d^T H d + 2 g^T d + const with H = W^T W and W^T r0 = g, the factors'
// Gauss-Newton model at x0 (each weighted by its robust loss's rho' there, as one step of iteratively reweighted least
// squares). Hundreds of views of a wall from keyframes that left the window become one 3-row residual.
#pragma once

#include <memory>
#include <vector>

#include "strata/graph/factor.h"
#include "strata/graph/factor_graph.h"

namespace strata {

class LinearPriorFactor final : public Factor {
 public:
  // x0: the variable's ambient parameters at the linearization point. W has tangentSize(type) columns and r0 its
  // rows. Throws InvalidArgument when the sizes disagree or W has no rows.
  LinearPriorFactor(Key key, VariableType type, const double* x0, MatrixX W, VectorX r0);
  int residualDimension() const override { return static_cast<int>(W_.rows()); }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;

 private:
  std::vector<double> x0_;
  MatrixX W_;
  VectorX r0_;
};

// The factors' Gauss-Newton model on `key` at the graph's current values, every other variable they touch held where
// it is. Factors that cannot be evaluated there are left out and listed in *left_out (when given). Returns null
// when the factors constrain the variable in no direction. Throws InvalidArgument when a factor does not touch `key`.
std::shared_ptr<LinearPriorFactor> linearPrior(const FactorGraph& graph, Key key, const std::vector<FactorId>& factors,
                                               std::vector<FactorId>* left_out = nullptr);

}  // namespace strata
