// Factor: one measurement constraint between variables of the graph, with its residual and Jacobians.
//
// The residual is already whitened (multiplied by the measurement's square-root information), so the
// factor's contribution to the objective is |r|^2 (or rho(|r|^2) with a robust loss).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "strata/core/key.h"
#include "strata/graph/variable.h"

namespace strata {

// A robust loss applied to the squared whitened residual; None means plain least squares.
struct RobustLoss {
  // Dcs: dynamic covariance scaling (Agarwal et al., ICRA 2013) with Phi = scale^2: the weight
  // min(1, 2 Phi / (Phi + |r|^2))^2, i.e. rho = |r|^2 up to Phi and 3 Phi - 4 Phi^2 / (Phi + |r|^2) beyond.
  enum class Kind { None, Huber, Cauchy, Dcs };
  Kind kind = Kind::None;
  double scale = 1.0;  // residual norm at which the loss starts to down-weight

  static RobustLoss none() { return {}; }
  static RobustLoss huber(double scale) { return {Kind::Huber, scale}; }
  static RobustLoss cauchy(double scale) { return {Kind::Cauchy, scale}; }
  static RobustLoss dcs(double scale) { return {Kind::Dcs, scale}; }

  // rho'(|r|^2): the weight of a factor's Gauss-Newton terms at this residual (iteratively reweighted least squares).
  double weight(double squared_norm) const {
    const double s2 = scale * scale;
    switch (kind) {
      case Kind::Huber: return squared_norm <= s2 ? 1.0 : scale / std::sqrt(squared_norm);
      case Kind::Cauchy: return 1.0 / (1.0 + squared_norm / s2);
      case Kind::Dcs: {
        const double s = std::min(1.0, 2 * s2 / (s2 + squared_norm));
        return s * s;
      }
      case Kind::None: break;
    }
    return 1.0;
  }
};

class Factor {
 public:
  Factor(std::vector<Key> keys, std::vector<VariableType> types) : keys_(std::move(keys)), types_(std::move(types)) {}
  virtual ~Factor() = default;

  const std::vector<Key>& keys() const { return keys_; }
  const std::vector<VariableType>& variableTypes() const { return types_; }
  virtual int residualDimension() const = 0;

  // values[i] points at the ambient parameters of keys()[i]. When jacobians is not null, each non-null
  // jacobians[i] receives the row-major residualDimension() x tangentSize(types[i]) derivative with respect
  // to the tangent increment of variable i. Returns false when the residual cannot be evaluated.
  virtual bool evaluate(const double* const* values, double* residuals, double** jacobians) const = 0;

  const RobustLoss& loss() const { return loss_; }
  void setLoss(const RobustLoss& loss) { loss_ = loss; }

 private:
  std::vector<Key> keys_;
  std::vector<VariableType> types_;
  RobustLoss loss_;
};

}  // namespace strata
