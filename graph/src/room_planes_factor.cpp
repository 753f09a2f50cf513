#include "strata/graph/room_planes_factor.h"

#include <cmath>
#include <set>
#include <string>

#include "strata/core/errors.h"

namespace strata {
namespace {

std::vector<Key> roomKeys(Key room, const std::vector<std::pair<Key, Key>>& pairs) {
  if (pairs.empty() || pairs.size() > 2) {
    throw InvalidArgument("a room needs one or two wall pairs, got " + std::to_string(pairs.size()));
  }
  std::vector<Key> keys{room};
  std::set<Key> seen;
  for (const auto& [a, b] : pairs) {
    for (Key k : {a, b}) {
      if (!seen.insert(k).second)
        throw InvalidArgument("room " + room.toString() + " uses wall " + k.toString() + " twice");
      keys.push_back(k);
    }
  }
  return keys;
}

std::vector<VariableType> roomTypes(std::size_t pairs) {
  std::vector<VariableType> types{VariableType::Point3};
  types.resize(1 + 2 * pairs, VariableType::Plane3);
  return types;
}

void checkSigma(double sigma, const char* what) {
  if (!(sigma > 0) || !std::isfinite(sigma)) {
    throw InvalidArgument(std::string("room ") + what + " sigma must be positive, got " + std::to_string(sigma));
  }
}

using RowJacobian = Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

}  // namespace

RoomPlanesFactor::RoomPlanesFactor(Key room, const std::vector<std::pair<Key, Key>>& wall_pairs, double centre_sigma,
                                   double parallel_sigma)
    : Factor(roomKeys(room, wall_pairs), roomTypes(wall_pairs.size())),
      centre_sigma_(centre_sigma),
      parallel_sigma_(parallel_sigma) {
  checkSigma(centre_sigma, "centre");
  checkSigma(parallel_sigma, "parallel");
}

RoomPlanesFactor::RoomPlanesFactor(Key room, const std::pair<Key, Key>& walls, double centre_sigma,
                                   double parallel_sigma, double along, double along_sigma)
    : RoomPlanesFactor(room, {walls}, centre_sigma, parallel_sigma) {
  checkSigma(along_sigma, "along");
  if (!std::isfinite(along)) throw InvalidArgument("corridor " + room.toString() + ": along position is not finite");
  along_ = along;
  along_sigma_ = along_sigma;
}

std::vector<std::pair<Key, Key>> RoomPlanesFactor::wallPairs() const {
  std::vector<std::pair<Key, Key>> out;
  for (int p = 0; p < pairs(); ++p) out.emplace_back(keys()[1 + 2 * p], keys()[2 + 2 * p]);
  return out;
}

bool RoomPlanesFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  const int m = residualDimension();
  const Eigen::Map<const Vector3> c(values[0]);
  const double wc = 0.5 / centre_sigma_, wp = 1.0 / parallel_sigma_;
  if (jacobians) {
    for (std::size_t i = 0; i < keys().size(); ++i) {
      if (jacobians[i]) RowJacobian(jacobians[i], m, 3).setZero();
    }
  }
  for (int p = 0; p < pairs(); ++p) {
    const int a = 1 + 2 * p, b = a + 1, row = 4 * p;
    const Plane3 pa(Eigen::Map<const Vector3>(values[a]), values[a][3]);
    const Plane3 pb(Eigen::Map<const Vector3>(values[b]), values[b][3]);
    residuals[row] = wc * (pa.signedDistance(c) - pb.signedDistance(c));
    Eigen::Map<Vector3>(residuals + row + 1) = wp * (pa.normal() + pb.normal());
    if (!jacobians) continue;
    if (jacobians[0]) RowJacobian(jacobians[0], m, 3).row(row) = wc * (pa.normal() - pb.normal()).transpose();
    const double sign[2] = {1, -1};
    const Plane3* plane[2] = {&pa, &pb};
    for (int s = 0; s < 2; ++s) {
      double* J = jacobians[a + s];
      if (!J) continue;
      const Eigen::Matrix<double, 3, 2> B = plane[s]->tangentBasis();
      RowJacobian Jm(J, m, 3);
      Jm.block<1, 2>(row, 0) = sign[s] * wc * (c.transpose() * B);
      Jm(row, 2) = sign[s] * wc;
      Jm.block<3, 2>(row + 1, 0) = wp * B;
    }
  }
  if (along_sigma_ > 0) {
    const int row = m - 1;
    Matrix3 M = Matrix3::Zero();  // u = M n
    M(0, 1) = -1;
    M(1, 0) = 1;
    const Plane3 pa(Eigen::Map<const Vector3>(values[1]), values[1][3]);
    const Vector3 u = M * pa.normal();
    residuals[row] = (u.dot(c) - along_) / along_sigma_;
    if (jacobians && jacobians[0]) RowJacobian(jacobians[0], m, 3).row(row) = u.transpose() / along_sigma_;
    if (jacobians && jacobians[1])
      RowJacobian(jacobians[1], m, 3).block<1, 2>(row, 0) = c.transpose() * M * pa.tangentBasis() / along_sigma_;
  }
  return true;
}

}  // namespace strata
