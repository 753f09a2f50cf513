// Two map planes that are one physical plane: a wall seen from two floors of a building (an outer wall, a
// stairwell's or a corridor's wall that runs through the slabs), kept per floor for association but tied here so
// that each floor's map agrees with the floor below in position and heading.
// Residual (4): [ (n_a - n_b) / sigma_normal ; (d_a - d_b) / sigma_distance ] for planes facing the same way.
// Jacobians (Plane3 tangent): d n / d(dn1, dn2) = B(n), d d / d dd = 1 (see RoomPlanesFactor).
#pragma once

#include "strata/graph/factor.h"

namespace strata {

class CoplanarFactor final : public Factor {
 public:
  // Throws InvalidArgument unless both sigmas are positive and finite, or when a == b.
  CoplanarFactor(Key a, Key b, double normal_sigma, double distance_sigma);
  int residualDimension() const override { return 4; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  double normalSigma() const { return normal_sigma_; }
  double distanceSigma() const { return distance_sigma_; }

 private:
  double normal_sigma_, distance_sigma_;
};

}  // namespace strata
