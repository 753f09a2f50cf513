#include "strata/graph/point_linearity.h"

#include <limits>

#include <Eigen/Cholesky>

#include "strata/core/errors.h"
#include "strata/graph/reprojection_factor.h"

namespace strata {

double pointLinearityIndex(const FactorGraph& graph, Key point, const std::vector<FactorId>& views) {
  constexpr double kInfinite = std::numeric_limits<double>::infinity();
  Matrix3 H = Matrix3::Zero();
  Vector3 centre = Vector3::Zero();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const auto* view = dynamic_cast<const ReprojectionFactor*>(&graph.factor(views[i]));
    if (!view || view->keys()[1] != point)
      throw InvalidArgument("pointLinearityIndex: each view must be a ReprojectionFactor on the point");
    const double* values[2] = {graph.parameters(view->keys()[0]), graph.parameters(point)};
    Eigen::Matrix<double, 2, 3, Eigen::RowMajor> J;
    double* jacobians[2] = {nullptr, J.data()};
    Vector2 r;
    if (!view->evaluate(values, r.data(), jacobians) || !J.allFinite()) return kInfinite;
    H.noalias() += view->loss().weight(r.squaredNorm()) * J.transpose() * J;
    if (i == 0) centre = (graph.pose3(view->keys()[0]) * view->bodyToCamera()).translation();
  }
  const Eigen::LDLT<Matrix3> ldlt(H);
  if (views.empty() || ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) return kInfinite;
  const Vector3 ray = graph.point3(point) - centre;
  const double d = ray.norm();
  if (!(d > 0)) return kInfinite;
  const Vector3 u = ray / d;
  const double variance = u.dot(ldlt.solve(u));
  return variance > 0 ? 4 * std::sqrt(variance) / d : kInfinite;
}

}  // namespace strata
