// An object's position o_w (Point3) seen from keyframe T_wb (Pose3, body) at z, in the body frame (a detection's
// box centre).
//
// Prediction: o_b = R^T (o_w - t). Residual (3): sqrt(information) (o_b - z). A detector's error grows with range
// and lies in the sensor's axes: the information is the measurement's, in the body frame.
#pragma once

#include "strata/core/se3.h"
#include "strata/graph/factor.h"

namespace strata {

class PoseObjectFactor final : public Factor {
 public:
  // Throws InvalidArgument when information is not positive definite.
  PoseObjectFactor(Key pose, Key object, const Vector3& measured, const Matrix3& information);
  int residualDimension() const override { return 3; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const Vector3& measured() const { return measured_; }
  const Matrix3& information() const { return information_; }

 private:
  Vector3 measured_;
  Matrix3 information_;
  Matrix3 sqrt_information_;
};

}  // namespace strata
