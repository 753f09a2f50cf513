#include "strata/graph/room_walls_factor.h"

#include <cmath>
#include <set>
#include <string>

#include "strata/core/errors.h"

namespace strata {
namespace {

std::vector<Key> roomKeys(Key room, const std::vector<Key>& walls) {
  if (walls.empty()) throw InvalidArgument("room " + room.toString() + " needs at least one wall");
  if (walls.size() > 7)
    throw InvalidArgument("room " + room.toString() + ": at most 7 walls");
  std::set<Key> seen;
  for (Key w : walls) {
    if (!seen.insert(w).second)
      throw InvalidArgument("room " + room.toString() + " uses wall " + w.toString() + " twice");
  }
  std::vector<Key> keys{room};
  keys.insert(keys.end(), walls.begin(), walls.end());
  return keys;
}

std::vector<VariableType> roomTypes(std::size_t walls) {
  std::vector<VariableType> types{VariableType::Point3};
  types.resize(1 + walls, VariableType::Plane3);
  return types;
}

using RowJacobian = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

}  // namespace

RoomWallsFactor::RoomWallsFactor(Key room, const std::vector<Key>& walls, const std::vector<double>& offsets,
                                 double sigma)
    : Factor(roomKeys(room, walls), roomTypes(walls.size())), offsets_(offsets), sigma_(sigma) {
  if (offsets.size() != walls.size()) {
    throw InvalidArgument("room " + room.toString() + ": " + std::to_string(walls.size()) + " walls but " +
                          std::to_string(offsets.size()) + " offsets");
  }
  for (double o : offsets) {
    if (!std::isfinite(o)) throw InvalidArgument("room " + room.toString() + ": a wall offset is not finite");
  }
  if (!(sigma > 0) || !std::isfinite(sigma)) {
    throw InvalidArgument("room " + room.toString() + ": sigma must be positive, got " + std::to_string(sigma));
  }
}

bool RoomWallsFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const int m = residualDimension();
  const Eigen::Map<const Vector3> c(values[0]);
  const double w = 1.0 / sigma_;
  if (jacobians) {
    for (std::size_t i = 0; i < keys().size(); ++i) {
      if (jacobians[i]) RowJacobian(jacobians[i], m, 3).setZero();
    }
  }
  for (int i = 0; i < m; ++i) {
    const Plane3 wall(Eigen::Map<const Vector3>(values[1 + i]), values[1 + i][3]);
    residuals[i] = w * (wall.signedDistance(c) - offsets_[static_cast<std::size_t>(i)]);
    if (!jacobians) continue;
    if (jacobians[0]) RowJacobian(jacobians[0], m, 3).row(i) = w * wall.normal().transpose();
    if (double* J = jacobians[1 + i]) {
      RowJacobian Jm(J, m, 3);
      Jm.block<1, 2>(i, 0) = w * (c.transpose() * wall.tangentBasis());
      Jm(i, 2) = w;
    }
  }
  return true;
}

}  // namespace strata
