#include "strata/graph/linear_prior_factor.h"

#include <algorithm>

#include "gaussian_square_root.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// d(x) = localCoordinates(x0, x) and D = the derivative of d(retract(x, eps)) at eps = 0. D is the identity where the
// retraction adds (Scalar, Point3, Pose2); for Pose3 and Plane3 it is close to it near x0 and taken by central
// differences, which are exact to about 1e-9 here (d is smooth, and 6 dimensions at most cost 12 evaluations).
void tangentStep(VariableType type, const double* x0, const double* x, double* d, MatrixX* D) {
  const int t = tangentSize(type);
  localCoordinates(type, x0, x, d);
  if (!D) return;
  D->setIdentity(t, t);
  if (type != VariableType::Pose3 && type != VariableType::Plane3) return;
  constexpr double kStep = 1e-6;
  double moved[kMaxAmbientSize], plus[kMaxTangentSize], minus[kMaxTangentSize], eps[kMaxTangentSize] = {};
  for (int j = 0; j < t; ++j) {
    eps[j] = kStep;
    retract(type, x, eps, moved);
    localCoordinates(type, x0, moved, plus);
    eps[j] = -kStep;
    retract(type, x, eps, moved);
    localCoordinates(type, x0, moved, minus);
    eps[j] = 0;
    for (int i = 0; i < t; ++i) (*D)(i, j) = (plus[i] - minus[i]) / (2 * kStep);
  }
}

}  // namespace

LinearPriorFactor::LinearPriorFactor(Key key, VariableType type, const double* x0, MatrixX W, VectorX r0)
    : Factor({key}, {type}), x0_(x0, x0 + ambientSize(type)), W_(std::move(W)), r0_(std::move(r0)) {
  if (W_.rows() == 0 || W_.cols() != tangentSize(type) || r0_.size() != W_.rows())
    throw InvalidArgument("LinearPriorFactor: W needs the variable's tangent size in columns, and r0 its rows");
}

bool LinearPriorFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const VariableType type = variableTypes()[0];
  const int t = tangentSize(type);
  double d[kMaxTangentSize];
  MatrixX D;
  const bool want = jacobians && jacobians[0];
  tangentStep(type, x0_.data(), values[0], d, want ? &D : nullptr);
  Eigen::Map<VectorX>(residuals, W_.rows()) = W_ * Eigen::Map<const VectorX>(d, t) + r0_;
  if (want) Eigen::Map<RowMajor>(jacobians[0], W_.rows(), t) = W_ * D;
  return true;
}

std::shared_ptr<LinearPriorFactor> linearPrior(const FactorGraph& graph, Key key, const std::vector<FactorId>& factors,
                                               std::vector<FactorId>* left_out) {
  const VariableType type = graph.type(key);
  const int t = tangentSize(type);
  MatrixX H = MatrixX::Zero(t, t);
  VectorX g = VectorX::Zero(t);
  std::vector<const double*> values;
  std::vector<double*> jacobians;
  RowMajor J;
  VectorX r;
  for (FactorId id : factors) {
    const Factor& factor = graph.factor(id);
    const std::vector<Key>& keys = factor.keys();
    const auto at = std::find(keys.begin(), keys.end(), key);
    if (at == keys.end()) throw InvalidArgument("linearPrior: a factor does not touch the variable");
    values.clear();
    for (Key k : keys) values.push_back(graph.parameters(k));
    jacobians.assign(keys.size(), nullptr);
    J.resize(factor.residualDimension(), t);
    jacobians[static_cast<std::size_t>(at - keys.begin())] = J.data();
    r.resize(factor.residualDimension());
    if (!factor.evaluate(values.data(), r.data(), jacobians.data()) || !r.allFinite() || !J.allFinite()) {
      if (left_out) left_out->push_back(id);
      continue;
    }
    const double w = factor.loss().weight(r.squaredNorm());
    H.noalias() += w * J.transpose() * J;
    g.noalias() += w * J.transpose() * r;
  }
  MatrixX W;
  VectorX r0;
  if (!detail::gaussianSquareRoot(0.5 * (H + H.transpose()), g, &W, &r0)) return nullptr;
  return std::make_shared<LinearPriorFactor>(key, type, graph.parameters(key), std::move(W), std::move(r0));
}

}  // namespace strata
