// The sum of many direct measurements z_i of one Scalar x, each with its sigma_i, as one factor: the same cost,
//   sum_i ((x - z_i) / sigma_i)^2 = W (x - mean)^2 + rest,
// with W = sum_i 1 / sigma_i^2, mean the weighted mean of the z_i and rest the weighted squared spread about it.
// Residual (2): [sqrt(W) (x - mean), sqrt(rest)]; the second is constant, so that the cost (and a solver's
// convergence tests on it) are those of the measurements themselves. Jacobian: [sqrt(W); 0].
//
// For a local optimization: a floor's travel height is measured by every keyframe on the floor (KeyframeFloorFactor,
// linear in the height), and the keyframes held constant are summed exactly into one factor.
#pragma once

#include "strata/graph/factor.h"

namespace strata {

// The running sum (weighted Welford: stable when the z_i are large and close together).
struct ScalarMeasurementSum {
  double weight = 0;  // W
  double mean = 0;
  double rest = 0;
  // Throws InvalidArgument unless z is finite and sigma positive and finite.
  void add(double z, double sigma);
  bool empty() const { return weight == 0; }
};

class ScalarMeasurementsFactor final : public Factor {
 public:
  // Throws InvalidArgument for an empty sum.
  ScalarMeasurementsFactor(Key scalar, const ScalarMeasurementSum& sum);
  int residualDimension() const override { return 2; }
  bool evaluate(const double* const* values, double* residuals, double** jacobians) const override;
  const ScalarMeasurementSum& sum() const { return sum_; }

 private:
  ScalarMeasurementSum sum_;
  double sqrt_weight_, sqrt_rest_;
};

}  // namespace strata
