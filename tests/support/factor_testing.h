// Checking a factor's analytic Jacobians against central differences through the variables' retractions.
#pragma once

#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "strata/graph/factor.h"

namespace strata::testing {

using Parameters = std::vector<std::vector<double>>;

inline Eigen::VectorXd residualAt(const Factor& f, const Parameters& values) {
  std::vector<const double*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.data());
  Eigen::VectorXd r(f.residualDimension());
  EXPECT_TRUE(f.evaluate(ptrs.data(), r.data(), nullptr));
  return r;
}

// Largest absolute difference between analytic and numerical Jacobians, over all variables.
inline double jacobianError(const Factor& f, const Parameters& values, double h = 1e-6) {
  const int m = f.residualDimension();
  std::vector<const double*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.data());
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> analytic;
  std::vector<double*> jac;
  for (VariableType t : f.variableTypes()) analytic.emplace_back(m, tangentSize(t));
  for (auto& J : analytic) jac.push_back(J.data());
  Eigen::VectorXd r(m);
  EXPECT_TRUE(f.evaluate(ptrs.data(), r.data(), jac.data()));
  double worst = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const VariableType type = f.variableTypes()[i];
    for (int c = 0; c < tangentSize(type); ++c) {
      Parameters plus = values, minus = values;
      std::vector<double> d(tangentSize(type), 0.0);
      d[c] = h;
      retract(type, values[i].data(), d.data(), plus[i].data());
      d[c] = -h;
      retract(type, values[i].data(), d.data(), minus[i].data());
      const Eigen::VectorXd numeric = (residualAt(f, plus) - residualAt(f, minus)) / (2 * h);
      worst = std::max(worst, (numeric - analytic[i].col(c)).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

inline std::vector<double> parametersOf(const Pose2& p) {
  std::vector<double> x(3);
  toParameters(p, x.data());
  return x;
}

inline std::vector<double> parametersOf(const SE3& p) {
  std::vector<double> x(7);
  toParameters(p, x.data());
  return x;
}

}  // namespace strata::testing
