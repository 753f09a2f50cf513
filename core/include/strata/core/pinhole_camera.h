// A pinhole camera without distortion: pixel = (fx x / z + cx, fy y / z + cy) for a point in the camera's optical
// frame (z forward, x right, y down).
#pragma once

#include "strata/core/types.h"

namespace strata {

struct PinholeCamera {
  double fx = 500, fy = 500, cx = 319.5, cy = 239.5;

  Vector2 project(const Vector3& p) const { return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy}; }
  // The ray through a pixel, scaled to z = 1.
  Vector3 ray(const Vector2& u) const { return {(u.x() - cx) / fx, (u.y() - cy) / fy, 1.0}; }
  // d project / d p at p.
  Eigen::Matrix<double, 2, 3> projectionJacobian(const Vector3& p) const {
    const double iz = 1.0 / p.z();
    Eigen::Matrix<double, 2, 3> J;
    J << fx * iz, 0, -fx * p.x() * iz * iz, 0, fy * iz, -fy * p.y() * iz * iz;
    return J;
  }
};

}  // namespace strata
