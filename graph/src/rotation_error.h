// Internal: g2o's rotation error vec(q) of a unit quaternion, and its derivative under right perturbation.
#pragma once

#include <Eigen/Geometry>

#include "strata/core/so3.h"

namespace strata::detail {

// For q(E) with w >= 0: e = vec(q), and d vec(q(E Exp(d))) / d d at d = 0 is G = 1/2 (w I + [v]x).
inline Eigen::Vector3d quaternionError(const Eigen::Quaterniond& q_in, Eigen::Matrix3d* G) {
  const double sign = q_in.w() < 0 ? -1.0 : 1.0;
  const Eigen::Vector3d v = sign * q_in.vec();
  if (G) *G = 0.5 * (sign * q_in.w() * Eigen::Matrix3d::Identity() + SO3::hat(v));
  return v;
}

}  // namespace strata::detail
