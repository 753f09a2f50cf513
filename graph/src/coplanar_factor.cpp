#include "strata/graph/coplanar_factor.h"

#include <cmath>
#include <string>

#include "strata/core/errors.h"
#include "strata/graph/variable.h"

namespace strata {

CoplanarFactor::CoplanarFactor(Key a, Key b, double normal_sigma, double distance_sigma)
    : Factor({a, b}, {VariableType::Plane3, VariableType::Plane3}),
      normal_sigma_(normal_sigma),
      distance_sigma_(distance_sigma) {
  for (double s : {normal_sigma, distance_sigma}) {
    if (!(s > 0) || !std::isfinite(s))
      throw InvalidArgument("coplanar sigma must be positive, got " + std::to_string(s));
  }
  if (a == b) throw InvalidArgument("a plane is trivially coplanar with itself: " + a.toString());
}

bool CoplanarFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const Plane3 a = plane3FromParameters(values[0]), b = plane3FromParameters(values[1]);
  const double wn = 1 / normal_sigma_, wd = 1 / distance_sigma_;
  Eigen::Map<Vector3> normal_part(residuals);
  normal_part = wn * (a.normal() - b.normal());
  residuals[3] = wd * (a.distance() - b.distance());
  if (!jacobians) return true;
  const Plane3* planes[2] = {&a, &b};
  for (int i = 0; i < 2; ++i) {
    if (!jacobians[i]) continue;
    const double sign = i == 0 ? 1 : -1;
    Eigen::Map<Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> J(jacobians[i]);
    J.setZero();
    J.topLeftCorner<3, 2>() = sign * wn * planes[i]->tangentBasis();
    J(3, 2) = sign * wd;
  }
  return true;
}

}  // namespace strata
