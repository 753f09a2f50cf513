// A map plane pi_w = (n_w, d_w) seen from keyframe T_wk as the measured plane z = (n_z, d_z) in the keyframe frame.
//
// Prediction: pi_k = T_wk^-1 * pi_w, i.e. n_k = R^T n_w and d_k = d_w + n_w . t.
// Residual (3): [ B(n_z)^T n_k ; d_k - d_z ], whitened by the measurement's square-root information, where B(n_z)
// is the measured normal's tangent basis (Plane3::tangentBasis). The first two entries are the sines of the normal's
// tilt away from n_z along the basis directions (zero when n_k = n_z); the measured and map planes use the same
// sign (the face seen, normal towards the sensor), which association checks.
#pragma once

#include "strata/core/plane3.h"
#include "strata/graph/factor.h"

namespace strata {

class PosePlaneFactor final : public Factor {
 public:
  // Throws InvalidArgument when information is not positive definite.
  PosePlaneFactor(Key pose, Key plane, const Plane3& measured, const Matrix3& information);
  int residualDimension() const override { return 3; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const Plane3& measured() const { return measured_; }
  const Matrix3& information() const { return information_; }

 private:
  Plane3 measured_;
  Matrix3 information_;
  Eigen::Matrix<double, 2, 3> basis_transpose_;
  Matrix3 sqrt_information_;
};

}  // namespace strata
