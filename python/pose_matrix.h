// Poses as Python gives them: 4 x 4 rigid transforms (numpy arrays).
#pragma once

#include "strata/core/errors.h"
#include "strata/core/se3.h"

namespace strata::python {

// Throws InvalidArgument when the rotation block is not a rotation (orthonormal within 1e-6, determinant +1).
inline SE3 se3Of(const Matrix4& T) {
  const Matrix3 R = T.topLeftCorner<3, 3>();
  if (!((R.transpose() * R - Matrix3::Identity()).norm() < 1e-6) || !(R.determinant() > 0)) {
    throw InvalidArgument("a pose is a 4 x 4 rigid transform: its rotation block is not a rotation");
  }
  return SE3(SO3::fromMatrix(R), T.topRightCorner<3, 1>());
}

}  // namespace strata::python
