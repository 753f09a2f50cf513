// A keyframe on a floor: the robot drives on the floor, so its sensor stays at the floor's travel height.
//
// The floor variable (Scalar) is the height of the sensor above the world origin while on that floor; the
// floor's elevation is that minus the sensor's mounting height. Residual (1): (t_z - h_floor) / sigma.
// Jacobians: d t_z / d [rho; phi] = [R row 3, 0] (t <- t + R rho), d / d h_floor = -1.
#pragma once

#include "strata/graph/factor.h"

namespace strata {

class KeyframeFloorFactor final : public Factor {
 public:
  // Throws InvalidArgument unless sigma is positive and finite.
  KeyframeFloorFactor(Key pose, Key floor, double sigma);
  int residualDimension() const override { return 1; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  double sigma() const { return sigma_; }

 private:
  double sigma_;
  double inverse_sigma_;
};

}  // namespace strata
