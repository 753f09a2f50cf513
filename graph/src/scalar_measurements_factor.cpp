#include "strata/graph/scalar_measurements_factor.h"

#include <cmath>
#include <string>

#include "strata/core/errors.h"

namespace strata {

void ScalarMeasurementSum::add(double z, double sigma) {
  if (!std::isfinite(z) || !(sigma > 0) || !std::isfinite(sigma)) {
    throw InvalidArgument("scalar measurement: needs a finite value and a positive sigma, got " + std::to_string(z) +
                          " and " + std::to_string(sigma));
  }
  const double w = 1 / (sigma * sigma);
  const double before = mean;
  weight += w;
  mean += (w / weight) * (z - before);
  rest += w * (z - before) * (z - mean);
}

ScalarMeasurementsFactor::ScalarMeasurementsFactor(Key scalar, const ScalarMeasurementSum& sum)
    : Factor({scalar}, {VariableType::Scalar}), sum_(sum) {
  if (sum.empty()) throw InvalidArgument("ScalarMeasurementsFactor: no measurement in the sum");
  sqrt_weight_ = std::sqrt(sum.weight);
  sqrt_rest_ = std::sqrt(std::max(0.0, sum.rest));
}

bool ScalarMeasurementsFactor::evaluate(const double* const* values, double* residuals, double** jacobians) const {
  residuals[0] = sqrt_weight_ * (values[0][0] - sum_.mean);
  residuals[1] = sqrt_rest_;
  if (jacobians && jacobians[0]) {
    jacobians[0][0] = sqrt_weight_;
    jacobians[0][1] = 0;
  }
  return true;
}

}  // namespace strata
