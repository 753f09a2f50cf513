// Internal: the square-root form of a Gaussian given by its information and gradient, which the marginal summaries
// (marginal_summary.cpp) and the held-factor priors (linear_prior_factor.cpp) keep as a factor's residual.
#pragma once

#include <algorithm>

#include "strata/core/types.h"

namespace strata::detail {

// Eigenvalues below this share of the largest are directions the factors do not constrain.
constexpr double kRankTolerance = 1e-10;

// 1 / lambda for the eigenvalues the factors constrain (above kRankTolerance of the largest), 0 for the others.
template <class Vector>
Vector constrainedInverse(const Vector& lambda) {
  const double floor = kRankTolerance * std::max(lambda.maxCoeff(), 0.0);
  Vector inverse = Vector::Zero(lambda.size());
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (lambda[i] > floor && lambda[i] > 0) inverse[i] = 1.0 / lambda[i];
  return inverse;
}

// W, r0 with |W e + r0|^2 = e^T H e + 2 g^T e + const: the Cholesky factor when H is positive definite, else the
// directions of H's positive eigenvalues. False when there are none. H must be symmetric.
bool gaussianSquareRoot(const MatrixX& H, const VectorX& g, MatrixX* W, VectorX* r0);

}  // namespace strata::detail
