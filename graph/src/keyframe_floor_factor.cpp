#include "strata/graph/keyframe_floor_factor.h"

#include <cmath>
#include <string>

#include <Eigen/Geometry>

#include "strata/core/errors.h"

namespace strata {

KeyframeFloorFactor::KeyframeFloorFactor(Key pose, Key floor, double sigma)
    : Factor({pose, floor}, {VariableType::Pose3, VariableType::Scalar}), sigma_(sigma) {
  if (!(sigma > 0) || !std::isfinite(sigma))
    throw InvalidArgument("floor sigma must be positive, got " + std::to_string(sigma));
  inverse_sigma_ = 1.0 / sigma;
}

bool KeyframeFloorFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const double tz = values[0][6], floor = values[1][0];
  residuals[0] = inverse_sigma_ * (tz - floor);
  if (!jacobians) return true;
  if (jacobians[0]) {
    const Matrix3 R = Eigen::Map<const Quaternion>(values[0]).toRotationMatrix();
    for (int i = 0; i < 3; ++i) jacobians[0][i] = inverse_sigma_ * R(2, i);
    for (int i = 3; i < 6; ++i) jacobians[0][i] = 0;
  }
  if (jacobians[1]) jacobians[1][0] = -inverse_sigma_;
  return true;
}

}  // namespace strata
