#include "strata/graph/marginal_summary.h"

#include <limits>

#include <gtest/gtest.h>

#include "factor_testing.h"
#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/local_optimizer.h"
#include "strata/graph/point_linearity.h"
#include "strata/graph/prior_factor.h"
#include "strata/graph/reprojection_factor.h"

namespace strata {
namespace {

const PinholeCamera kCamera{500, 500, 320, 240};
// The camera looking along the body's x axis.
const SE3 kBodyCamera(SO3::fromMatrix((Matrix3() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished()), Vector3(0.1, 0, 0.3));

// Four keyframes stepping 0.4 m ahead and `sideways` m to the side with odometry (1 cm, 0.6 degrees), 40 points 4-9 m
// ahead of them seen from every one with 1 px noise (the views alone do not fix the scale), and a prior on the first;
// the estimate starts off the truth by the given noise.
struct Scene {
  FactorGraph graph;
  std::vector<SE3> truth;
  std::vector<FactorId> views;
};

Scene scene(std::uint64_t seed, double start_noise, double sideways = 1.0, bool robust = false) {
  Rng rng(seed);
  Scene s;
  for (int k = 0; k < 4; ++k) {
    s.truth.emplace_back(SO3::exp(Vector3(0, 0, 0.05 * k)), Vector3(0.4 * k, sideways * k, 0));
    const Vector3 dt = rng.normal3(start_noise), dr = rng.normal3(start_noise);  // GCC's order
    s.graph.addPose3(X(k), s.truth.back() * SE3(SO3::exp(dr), dt));
  }
  s.graph.emplace<PriorFactorSE3>(X(0), s.truth[0], Matrix6::Identity() * 1e4);
  for (int k = 0; k + 1 < 4; ++k) {
    const Vector3 dt = rng.normal3(0.01), dr = rng.normal3(0.002);  // GCC's order
    const SE3 odometry = s.truth[k].inverse() * s.truth[k + 1] * SE3(SO3::exp(dr), dt);
    s.graph.emplace<BetweenFactorSE3>(X(k), X(k + 1), odometry, Matrix6::Identity() * 1e4);
  }
  for (int j = 0; j < 40; ++j) {
    // Each draw sequenced, last coordinate first: the order GCC gives a constructor's arguments (core/random.h).
    const double pz = rng.uniform(-1, 2), py = rng.uniform(-3, 3), px = rng.uniform(4, 9);
    const Vector3 point(px, py, pz);
    s.graph.addPoint3(L(j), point + rng.normal3(start_noise));
    for (int k = 0; k < 4; ++k) {
      const Vector3 in_camera = (s.truth[k] * kBodyCamera).inverse() * point;
      const double dv = rng.normal(0, 1), du = rng.normal(0, 1);
      const Vector2 pixel = kCamera.project(in_camera) + Vector2(du, dv);
      auto view = std::make_shared<ReprojectionFactor>(X(k), L(j), pixel, kCamera, kBodyCamera, 1.0);
      if (robust) view->setLoss(RobustLoss::huber(2.0));
      s.views.push_back(s.graph.add(view));
    }
  }
  return s;
}

// Converged to the last bits: the views alone leave the scale free, and the default tests stop early along it.
OptimizerOptions tight() {
  OptimizerOptions options;
  options.max_iterations = 200;
  options.function_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  return options;
}

std::vector<Key> poses() { return {X(0), X(1), X(2), X(3)}; }

double largestTranslationDifference(const FactorGraph& a, const FactorGraph& b) {
  double worst = 0;
  for (Key k : poses()) worst = std::max(worst, (a.pose3(k).translation() - b.pose3(k).translation()).norm());
  return worst;
}

}  // namespace

TEST(RelativePosesFactor, ResidualIsTheOffsetAtItsLinearizationAndKnownAwayFromIt) {
  const SE3 a(SO3::exp(Vector3(0.1, -0.2, 0.3)), Vector3(1, 2, 3));
  const SE3 b = a * SE3(SO3::exp(Vector3(0, 0, 0.2)), Vector3(0.5, 0, 0));
  MatrixX W = MatrixX::Identity(6, 6) * 2.0;
  VectorX r0 = VectorX::Constant(6, 0.5);
  const RelativePosesFactor f({X(0), X(1)}, {a.inverse() * b}, W, r0);
  EXPECT_NEAR((testing::residualAt(f, {testing::parametersOf(a), testing::parametersOf(b)}) - r0).norm(), 0, 1e-12);
  // Moving the second pose 0.1 m along the first's x axis: e's translation is 0.1 along the relative frame's x.
  const SE3 moved = SE3(SO3(), Vector3(0.1, 0, 0)) * b;  // world x differs from a's; compare with BetweenFactorSE3
  const BetweenFactorSE3 error(X(0), X(1), a.inverse() * b, Matrix6::Identity());
  const Eigen::VectorXd e = testing::residualAt(error, {testing::parametersOf(a), testing::parametersOf(moved)});
  const Eigen::VectorXd r = testing::residualAt(f, {testing::parametersOf(a), testing::parametersOf(moved)});
  EXPECT_NEAR((r - (2.0 * e + r0)).norm(), 0, 1e-12);
  EXPECT_GT(e.norm(), 0.05);
}

TEST(RelativePosesFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<SE3> at;
    for (int i = 0; i < 4; ++i) at.emplace_back(SO3::exp(rng.normal3(0.5)), rng.normal3(2.0));
    std::vector<SE3> relative;
    for (int i = 1; i < 4; ++i)
      relative.push_back(at[0].inverse() * at[i] * SE3(SO3::exp(rng.normal3(0.05)), rng.normal3(0.1)));
    const MatrixX W = MatrixX::Random(10, 18);
    const RelativePosesFactor f({X(0), X(1), X(2), X(3)}, relative, W, VectorX::Random(10));
    testing::Parameters values;
    for (const SE3& p : at) values.push_back(testing::parametersOf(p));
    EXPECT_LT(testing::jacobianError(f, values), 1e-6);
  }
}

TEST(RelativePosesFactor, UnchangedWhenAllPosesMoveRigidly) {
  Rng rng(6);
  std::vector<SE3> at;
  for (int i = 0; i < 3; ++i) at.emplace_back(SO3::exp(rng.normal3(0.3)), rng.normal3(1.0));
  const RelativePosesFactor f({X(0), X(1), X(2)}, {SE3(), SE3(SO3(), Vector3(1, 0, 0))}, MatrixX::Random(8, 12),
                              VectorX::Random(8));
  const SE3 rigid(SO3::exp(Vector3(0.4, -1.0, 2.0)), Vector3(10, -5, 3));
  testing::Parameters before, after;
  for (const SE3& p : at) {
    before.push_back(testing::parametersOf(p));
    after.push_back(testing::parametersOf(rigid * p));
  }
  EXPECT_NEAR((testing::residualAt(f, before) - testing::residualAt(f, after)).norm(), 0, 1e-9);
}

TEST(RelativePosesFactor, RefusesSizesThatDisagree) {
  EXPECT_THROW(RelativePosesFactor({X(0)}, {}, MatrixX::Identity(6, 6), VectorX::Zero(6)), InvalidArgument);
  EXPECT_THROW(RelativePosesFactor({X(0), X(1)}, {SE3()}, MatrixX::Identity(6, 5), VectorX::Zero(6)), InvalidArgument);
  EXPECT_THROW(RelativePosesFactor({X(0), X(1)}, {SE3()}, MatrixX::Identity(6, 6), VectorX::Zero(5)), InvalidArgument);
}

// At the optimum the summary's gradient is zero: a solve with it in place of the views stays there.
TEST(MarginalSummary, KeepsTheOptimumWhereItIs) {
  Scene s = scene(11, 0.02);
  const OptimizerOptions options = tight();
  LocalOptimizer(s.graph, options).optimize();
  const FactorGraph optimum = s.graph;
  FactorSubstitution summary{s.views, {summarizeOnPoses(s.graph, s.views, poses())}};
  ASSERT_TRUE(summary.by.front());
  LocalOptimizer(s.graph, options).optimize(summary);
  EXPECT_LT(largestTranslationDifference(s.graph, optimum), 1e-7);
}

// From a start a millimetre off (right in the small, as the mapper's local windows leave the map), summarized there:
// the solve lands where the full problem's does, within the linearization's error, and far closer than without the
// views. With robust losses the summary keeps the weights of the start, so it lands less close.
TEST(MarginalSummary, FindsThePosesTheFullProblemFinds) {
  for (std::uint64_t seed : {1, 2, 3}) {
    for (bool robust : {false, true}) {
      Scene s = scene(seed, 0.001, 1.0, robust);
      FactorGraph full = s.graph, without = s.graph;
      LocalOptimizer(full, tight()).optimize();
      FactorSubstitution summary{s.views, {summarizeOnPoses(s.graph, s.views, poses())}};
      LocalOptimizer(s.graph, tight()).optimize(summary);
      FactorSubstitution none{s.views, {}};
      LocalOptimizer(without, tight()).optimize(none);
      const double error = largestTranslationDifference(s.graph, full);
      EXPECT_LT(error, robust ? 4e-3 : 1e-3) << "seed " << seed;
      EXPECT_LT(error, (robust ? 0.5 : 0.1) * largestTranslationDifference(without, full)) << "seed " << seed;
    }
  }
}

// Seen over a short baseline (0.05 m sideways per keyframe), most points are far from linear over their depth's
// uncertainty, and a Gauss-Newton summary of them misleads the solve; summarizing only the linear ones
// (pointLinearityIndex < 0.1) and keeping the others as they are finds the full problem's poses again.
TEST(MarginalSummary, OnlyPointsThatAreLinearEnoughAreWorthSummarizing) {
  Scene s = scene(1, 0.001, 0.05);
  FactorGraph full = s.graph, everything = s.graph;
  LocalOptimizer(full, tight()).optimize();
  FactorSubstitution all{s.views, {summarizeOnPoses(everything, s.views, poses())}};
  LocalOptimizer(everything, tight()).optimize(all);
  std::vector<FactorId> linear;
  for (int j = 0; j < 40; ++j) {
    const std::vector<FactorId> views(s.views.begin() + 4 * j, s.views.begin() + 4 * (j + 1));
    if (pointLinearityIndex(s.graph, L(j), views) < 0.1) linear.insert(linear.end(), views.begin(), views.end());
  }
  ASSERT_FALSE(linear.empty());
  ASSERT_LT(linear.size(), s.views.size());
  FactorSubstitution some{linear, {summarizeOnPoses(s.graph, linear, poses())}};
  LocalOptimizer(s.graph, tight()).optimize(some);
  EXPECT_GT(largestTranslationDifference(everything, full), 5e-3);
  EXPECT_LT(largestTranslationDifference(s.graph, full), 2e-3);
}

// Two cameras b apart, a point d ahead of the first: sigma_d ~= d^2 sqrt(2) sigma / (f b) for views of sigma pixels
// (the disparity is the difference of two measurements).
TEST(PointLinearity, KnownDepthUncertaintyOfTwoViews) {
  const PinholeCamera camera{500, 500, 320, 240};
  const SE3 identity;
  for (double d : {2.0, 5.0, 10.0}) {
    const double b = 0.5;
    FactorGraph g;
    g.addPose3(X(0), SE3());
    g.addPose3(X(1), SE3(SO3(), Vector3(b, 0, 0)));
    g.addPoint3(L(0), Vector3(0, 0, d));
    std::vector<FactorId> views;
    for (int k = 0; k < 2; ++k) {
      const Vector3 in_camera = g.pose3(X(k)).inverse() * g.point3(L(0));
      views.push_back(g.emplace<ReprojectionFactor>(X(k), L(0), camera.project(in_camera), camera, identity, 1.0));
    }
    const double sigma_d = d * d * std::sqrt(2.0) / (500 * b);
    EXPECT_NEAR(pointLinearityIndex(g, L(0), views), 4 * sigma_d / d, 0.1 * 4 * sigma_d / d) << "d " << d;
  }
  FactorGraph g;
  g.addPose3(X(0), SE3());
  g.addPoint3(L(0), Vector3(0, 0, 3));
  const FactorId one = g.emplace<ReprojectionFactor>(X(0), L(0), Vector2(320, 240), camera, identity, 1.0);
  EXPECT_EQ(pointLinearityIndex(g, L(0), {one}), std::numeric_limits<double>::infinity());  // free along the ray
}
TEST(MarginalSummary, RefusesWhatItCannotEliminate) {
  Scene s = scene(4, 0.0);
  const FactorId joint = s.graph.emplace<PriorFactorSE3>(X(3), s.truth[3], Matrix6::Identity());
  std::vector<FactorId> views = s.views;
  // L(0)'s views without one: L(0) keeps a factor outside.
  std::vector<FactorId> partial(s.views.begin() + 1, s.views.end());
  EXPECT_THROW(summarizeOnPoses(s.graph, partial, poses()), InvalidArgument);
  EXPECT_THROW(summarizeOnPoses(s.graph, views, {X(0)}), InvalidArgument);
  views.push_back(joint);
  EXPECT_NO_THROW(summarizeOnPoses(s.graph, views, poses()));  // a factor on the poses alone is summarized too
}

TEST(MarginalSummary, NothingToSayIsNull) {
  Scene s = scene(4, 0.0);
  EXPECT_EQ(summarizeOnPoses(s.graph, {}, poses()), nullptr);
}

}  // namespace strata
