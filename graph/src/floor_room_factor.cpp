#include "strata/graph/floor_room_factor.h"

#include <cmath>
#include <string>

#include "strata/core/errors.h"

namespace strata {

FloorRoomFactor::FloorRoomFactor(Key floor, Key room, double sigma)
    : Factor({floor, room}, {VariableType::Scalar, VariableType::Point3}), sigma_(sigma) {
  if (!(sigma > 0) || !std::isfinite(sigma))
    throw InvalidArgument("room height sigma must be positive, got " + std::to_string(sigma));
}

bool FloorRoomFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  residuals[0] = (values[1][2] - values[0][0]) / sigma_;
  if (!jacobians) return true;
  if (jacobians[0]) jacobians[0][0] = -1 / sigma_;
  if (jacobians[1]) {
    jacobians[1][0] = jacobians[1][1] = 0;
    jacobians[1][2] = 1 / sigma_;
  }
  return true;
}

}  // namespace strata
