// bench/dynamic's summary (eval/weighting_gain.h) on runs with a known answer.
#include <gtest/gtest.h>

#include <cmath>

#include "strata/core/errors.h"
#include "strata/eval/weighting_gain.h"

namespace strata::eval {
namespace {

TEST(WeightingGain, MeanRatiosAndTheShareOfTheOraclesGain) {
  // on/off 0.9 and 0.8 (mean 0.85), truth/off 0.8 and 0.6 (mean 0.7): the weights take 15% off of 30%.
  const WeightingGain g = weightingGain({{1.0, 0.9, 0.8}, {2.0, 1.6, 1.2}});
  EXPECT_EQ(g.runs, 2u);
  EXPECT_NEAR(g.on_ratio, 0.85, 1e-12);
  EXPECT_NEAR(g.truth_ratio, 0.7, 1e-12);
  EXPECT_NEAR(g.share, 0.5, 1e-12);
  EXPECT_NEAR(g.worst_on_ratio, 0.9, 1e-12);
  EXPECT_TRUE(std::isnan(g.placebo_ratio));
}

TEST(WeightingGain, ThePlaceboOfTheRunsThatHaveOne) {
  // placebo/off 1.1 and 0.95 (mean 1.025, farthest from 1 by 0.1); the third run has none.
  const WeightingGain g = weightingGain({{1.0, 0.9, 0.8, {1.1}}, {2.0, 1.6, 1.2, {1.9}}, {1.0, 1.0, 1.0, {}}});
  EXPECT_NEAR(g.placebo_ratio, 1.025, 1e-12);
  EXPECT_NEAR(g.placebo_spread, 0.1, 1e-12);
}

TEST(WeightingGain, HowOftenEachIsAboveTheBound) {
  // on/off 1.05, 0.9, 1.02, 1.2: two of four above 1.03; truth/off 0.9, 1.04, 1.0, 1.0: one; the placebo's four
  // draws 1.1, 0.97 (run 1) and 1.031, 0.9 (run 2): two of four, the draws counted, not the runs.
  const WeightingGain g = weightingGain(
      {{1.0, 1.05, 0.9, {1.1, 0.97}}, {1.0, 0.9, 1.04, {1.031, 0.9}}, {1.0, 1.02, 1.0, {}}, {1.0, 1.2, 1.0, {}}});
  EXPECT_NEAR(g.on_above, 0.5, 1e-12);
  EXPECT_NEAR(g.truth_above, 0.25, 1e-12);
  EXPECT_NEAR(g.placebo_above, 0.5, 1e-12);
  EXPECT_NEAR(g.placebo_ratio, (1.1 + 0.97 + 1.031 + 0.9) / 4, 1e-12);
  EXPECT_NEAR(g.placebo_spread, 0.1, 1e-12);
  // Another bound: none above 1.25.
  const WeightingGain loose = weightingGain({{1.0, 1.2, 1.0, {1.1}}}, 1.25);
  EXPECT_EQ(loose.on_above, 0.0);
  EXPECT_EQ(loose.placebo_above, 0.0);
  EXPECT_TRUE(std::isnan(weightingGain({{1.0, 1.2, 1.0, {}}}).placebo_above));
}

TEST(WeightingGain, WeightsThatHurtAndAnOracleThatGainsNothing) {
  const WeightingGain hurt = weightingGain({{1.0, 1.1, 0.5}});
  EXPECT_NEAR(hurt.share, -0.2, 1e-12);
  EXPECT_NEAR(hurt.worst_on_ratio, 1.1, 1e-12);
  EXPECT_TRUE(std::isnan(weightingGain({{1.0, 0.9, 1.0}}).share));
}

TEST(WeightingGain, RefusesNoRunsAndErrorsThatAreNotPositive) {
  EXPECT_THROW(weightingGain({}), InvalidArgument);
  EXPECT_THROW(weightingGain({{0.0, 1.0, 1.0}}), InvalidArgument);
  EXPECT_THROW(weightingGain({{1.0, std::nan(""), 1.0}}), InvalidArgument);
  EXPECT_THROW(weightingGain({{1.0, 1.0, 1.0, {-1.0}}}), InvalidArgument);
  EXPECT_THROW(weightingGain({{1.0, 1.0, 1.0, {1.0, 0.0}}}), InvalidArgument);
}

}  // namespace
}  // namespace strata::eval
