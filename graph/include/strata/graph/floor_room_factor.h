// A room on its floor: the room's centre (Point3) is kept at the floor's travel height (Scalar, see
// KeyframeFloorFactor), so rooms move with their floor and never drift between floors.
// Residual (1): (c_z - h_floor) / sigma. Jacobians: d/dc = [0, 0, 1] / sigma, d/dh = -1 / sigma.
#pragma once

#include "strata/graph/factor.h"

namespace strata {

class FloorRoomFactor final : public Factor {
 public:
  // Throws InvalidArgument unless sigma is positive and finite.
  FloorRoomFactor(Key floor, Key room, double sigma);
  int residualDimension() const override { return 1; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  double sigma() const { return sigma_; }

 private:
  double sigma_;
};

}  // namespace strata
