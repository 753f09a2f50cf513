// ScalarMeasurementsFactor: its residual, its Jacobian, and a local solve with a floor's held measurements summed
// into one such factor reaching the solve with all of them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "factor_testing.h"
#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/keyframe_floor_factor.h"
#include "strata/graph/local_optimizer.h"
#include "strata/graph/scalar_measurements_factor.h"

namespace strata {

using testing::residualAt;

TEST(ScalarMeasurementsFactor, CostIsTheSumOfTheMeasurementsCosts) {
  // 1.0 (sigma 0.5), 2.0 and 4.0 (sigma 1): W = 6, mean = (4 + 2 + 4) / 6 = 5/3.
  ScalarMeasurementSum sum;
  sum.add(1.0, 0.5);
  sum.add(2.0, 1.0);
  sum.add(4.0, 1.0);
  EXPECT_NEAR(sum.weight, 6.0, 1e-12);
  EXPECT_NEAR(sum.mean, 5.0 / 3.0, 1e-12);
  const ScalarMeasurementsFactor f(F(0), sum);
  for (double x : {-1.0, 0.0, 5.0 / 3.0, 2.5, 10.0}) {
    const double separate = 4 * (x - 1) * (x - 1) + (x - 2) * (x - 2) + (x - 4) * (x - 4);
    EXPECT_NEAR(residualAt(f, {{x}}).squaredNorm(), separate, 1e-9) << x;
  }
  EXPECT_NEAR(residualAt(f, {{5.0 / 3.0}})(0), 0.0, 1e-12);
}

TEST(ScalarMeasurementsFactor, StaysExactForLargeCloseValues) {
  // Heights of a floor 1 km up, a millimetre apart: the spread must not cancel away.
  ScalarMeasurementSum sum;
  for (int i = 0; i < 1000; ++i) sum.add(1000.0 + 0.001 * (i % 2), 0.01);
  const ScalarMeasurementsFactor f(F(0), sum);
  const double x = 1000.0;  // half the values are 0.001 off: 500 * (0.001 / 0.01)^2 = 5
  EXPECT_NEAR(residualAt(f, {{x}}).squaredNorm(), 5.0, 1e-6);
}

TEST(ScalarMeasurementsFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(31);
  ScalarMeasurementSum sum;
  for (int i = 0; i < 5; ++i) sum.add(rng.normal(0, 2), rng.uniform(0.01, 0.5));
  const ScalarMeasurementsFactor f(F(0), sum);
  for (int k = 0; k < 10; ++k) EXPECT_LT(testing::jacobianError(f, {{rng.normal(0, 3)}}), 1e-6);
}

TEST(ScalarMeasurementsFactor, RefusesBadMeasurementsAndAnEmptySum) {
  ScalarMeasurementSum sum;
  EXPECT_THROW(ScalarMeasurementsFactor(F(0), sum), InvalidArgument);
  EXPECT_THROW(sum.add(std::nan(""), 1.0), InvalidArgument);
  EXPECT_THROW(sum.add(1.0, 0.0), InvalidArgument);
  EXPECT_THROW(sum.add(1.0, std::numeric_limits<double>::infinity()), InvalidArgument);
  EXPECT_TRUE(sum.empty());
}

// Twenty keyframes on a floor, the first fifteen held; the floor's height and the last five poses are free.
FactorGraph floorWindow(std::vector<FactorId>* held_measurements, ScalarMeasurementSum* held) {
  Rng rng(32);
  FactorGraph g;
  g.addScalar(F(0), 1.3);
  for (int k = 0; k < 20; ++k) {
    g.addPose3(X(k), SE3(SO3::exp(rng.normal3(0.05)), Vector3(k, 0, 1.2 + rng.normal(0, 0.03))));
    const FactorId id = g.emplace<KeyframeFloorFactor>(X(k), F(0), 0.02);
    if (k > 0) g.emplace<BetweenFactorSE3>(X(k - 1), X(k), SE3(SO3::identity(), Vector3(1, 0, 0)), Matrix6::Identity());
    if (k < 15) {
      g.setConstant(X(k));
      held_measurements->push_back(id);
      held->add(g.pose3(X(k)).translation().z(), 0.02);
    }
  }
  return g;
}

TEST(LocalOptimizer, HeldMeasurementsSummedGiveTheSameSolve) {
  std::vector<FactorId> ids;
  ScalarMeasurementSum held;
  FactorGraph all = floorWindow(&ids, &held);
  std::vector<FactorId> unused;
  ScalarMeasurementSum unused_sum;
  FactorGraph summed = floorWindow(&unused, &unused_sum);
  const OptimizationSummary a = LocalOptimizer(all).optimize();
  FactorSubstitution s;
  s.replaced = ids;
  s.by.push_back(std::make_shared<ScalarMeasurementsFactor>(F(0), held));
  const OptimizationSummary b = LocalOptimizer(summed).optimize(s);
  ASSERT_TRUE(a.converged && b.converged) << a.toString() << b.toString();
  EXPECT_NEAR(a.final_cost, b.final_cost, 1e-9 * a.final_cost);  // the same cost, the constant part included
  EXPECT_NEAR(summed.scalar(F(0)), all.scalar(F(0)), 1e-10);
  for (int k = 15; k < 20; ++k) EXPECT_TRUE(summed.pose3(X(k)).isApprox(all.pose3(X(k)), 1e-10)) << k;
  EXPECT_NE(summed.scalar(F(0)), 1.3);  // it did move
  std::reverse(s.replaced.begin(), s.replaced.end());
  EXPECT_THROW(LocalOptimizer(summed).optimize(s), InvalidArgument);
}

}  // namespace strata
