#include "strata/graph/variable.h"

#include <algorithm>

#include <Eigen/Geometry>

namespace strata {

int ambientSize(VariableType type) {
  switch (type) {
    case VariableType::Pose2: return 3;
    case VariableType::Plane3: return 4;
    case VariableType::Scalar: return 1;
    case VariableType::Point3: return 3;
    case VariableType::Pose3: break;
  }
  return 7;
}

int tangentSize(VariableType type) {
  switch (type) {
    case VariableType::Pose2: return 3;
    case VariableType::Plane3: return 3;
    case VariableType::Scalar: return 1;
    case VariableType::Point3: return 3;
    case VariableType::Pose3: break;
  }
  return 6;
}

const char* toString(VariableType type) {
  switch (type) {
    case VariableType::Pose2: return "Pose2";
    case VariableType::Plane3: return "Plane3";
    case VariableType::Scalar: return "Scalar";
    case VariableType::Point3: return "Point3";
    case VariableType::Pose3: break;
  }
  return "Pose3";
}

void retract(VariableType type, const double* x, const double* delta, double* x_plus) {
  if (type == VariableType::Pose2 || type == VariableType::Scalar || type == VariableType::Point3) {
    for (int i = 0; i < ambientSize(type); ++i) x_plus[i] = x[i] + delta[i];
    return;
  }
  if (type == VariableType::Plane3) {
    toParameters(plane3FromParameters(x).retract(Eigen::Map<const Vector3>(delta)), x_plus);
    return;
  }
  // x * Exp(delta): translation and rotation move together along the SE(3) geodesic.
  const SE3 updated = pose3FromParameters(x) * SE3::exp(Eigen::Map<const Vector6>(delta));
  toParameters(updated, x_plus);
}

void localCoordinates(VariableType type, const double* x, const double* y, double* delta) {
  switch (type) {
    case VariableType::Pose2:
      delta[0] = y[0] - x[0];
      delta[1] = y[1] - x[1];
      delta[2] = wrapAngle(y[2] - x[2]);
      return;
    case VariableType::Scalar:
    case VariableType::Point3:
      for (int i = 0; i < ambientSize(type); ++i) delta[i] = y[i] - x[i];
      return;
    case VariableType::Plane3: {
      const Vector3 d = plane3FromParameters(x).localCoordinates(plane3FromParameters(y));
      std::copy(d.data(), d.data() + 3, delta);
      return;
    }
    case VariableType::Pose3: {
      const Vector6 xi = pose3FromParameters(x).between(pose3FromParameters(y)).log();
      std::copy(xi.data(), xi.data() + 6, delta);
      return;
    }
  }
}

void toParameters(const Plane3& plane, double* x) {
  Eigen::Map<Vector3> n(x);
  n = plane.normal();
  x[3] = plane.distance();
}

Plane3 plane3FromParameters(const double* x) { return Plane3(Eigen::Map<const Vector3>(x), x[3]); }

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
