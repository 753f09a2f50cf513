#include "strata/graph/variable.h"

#include <Eigen/Geometry>

namespace strata {

int ambientSize(VariableType type) { return type == VariableType::Pose2 ? 3 : 7; }

int tangentSize(VariableType type) { return type == VariableType::Pose2 ? 3 : 6; }

const char* toString(VariableType type) { return type == VariableType::Pose2 ? "Pose2" : "Pose3"; }

void retract(VariableType type, const double* x, const double* delta, double* x_plus) {
  if (type == VariableType::Pose2) {
    for (int i = 0; i < 3; ++i) x_plus[i] = x[i] + delta[i];
    return;
  }
  // x * Exp(delta): translation and rotation move together along the SE(3) geodesic.
  const SE3 updated = pose3FromParameters(x) * SE3::exp(Eigen::Map<const Vector6>(delta));
  toParameters(updated, x_plus);
}

void toParameters(const Pose2& pose, double* x) {
  x[0] = pose.x();
  x[1] = pose.y();
  x[2] = pose.theta();
}

void toParameters(const SE3& pose, double* x) {
  Eigen::Map<Quaternion> q(x);
  q = pose.rotation().quaternion();
  Eigen::Map<Vector3> t(x + 4);
  t = pose.translation();
}

Pose2 pose2FromParameters(const double* x) { return Pose2(x[0], x[1], x[2]); }

SE3 pose3FromParameters(const double* x) {
  return SE3(SO3::fromQuaternion(Eigen::Map<const Quaternion>(x)), Eigen::Map<const Vector3>(x + 4));
}

}  // namespace strata
