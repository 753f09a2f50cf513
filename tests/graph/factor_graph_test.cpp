#include "strata/graph/factor_graph.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/prior_factor.h"

namespace strata {

TEST(FactorGraph, StoresTypedVariables) {
  FactorGraph g;
  g.addPose2(X(0), Pose2(1, 2, 0.3));
  g.addPose3(X(1), SE3(SO3::exp(Vector3(0, 0, 1)), Vector3(1, 2, 3)));
  EXPECT_EQ(g.type(X(0)), VariableType::Pose2);
  EXPECT_TRUE(g.pose2(X(0)).isApprox(Pose2(1, 2, 0.3)));
  EXPECT_TRUE(g.pose3(X(1)).translation().isApprox(Vector3(1, 2, 3)));
  EXPECT_THROW(g.addPose2(X(0), Pose2()), InvalidArgument);
  EXPECT_THROW(g.pose3(X(0)), InvalidArgument);
  EXPECT_THROW(g.pose2(X(7)), InvalidArgument);
}

TEST(FactorGraph, RejectsFactorsOnMissingOrMistypedVariables) {
  FactorGraph g;
  g.addPose2(X(0), Pose2());
  g.addPose3(X(1), SE3());
  EXPECT_THROW(g.emplace<BetweenFactorSE2>(X(0), X(1), Pose2(), Matrix3::Identity()), InvalidArgument);
  EXPECT_THROW(g.emplace<BetweenFactorSE2>(X(0), X(5), Pose2(), Matrix3::Identity()), InvalidArgument);
  EXPECT_TRUE(g.factors().empty());
}

TEST(FactorGraph, CopiesAndMovesLookUpTheirOwnVariablesAndFactors) {
  auto original = std::make_unique<FactorGraph>();
  original->addPose3(X(0), SE3());
  original->addPose3(X(1), SE3(SO3(), Vector3(1, 0, 0)));
  const FactorId a = original->emplace<BetweenFactorSE3>(X(0), X(1), SE3(), Matrix6::Identity());
  const FactorId b = original->emplace<BetweenFactorSE3>(X(0), X(1), SE3(), Matrix6::Identity());
  original->remove(a);
  FactorGraph copy = *original;
  FactorGraph assigned;
  assigned.addPose3(X(7), SE3());
  assigned = copy;
  copy.setPose3(X(1), SE3(SO3(), Vector3(2, 0, 0)));
  EXPECT_DOUBLE_EQ(original->pose3(X(1)).translation().x(), 1.0);  // the copy has storage of its own
  original.reset();
  for (const FactorGraph* g : {&copy, &assigned}) {
    EXPECT_FALSE(g->contains(a));
    EXPECT_TRUE(g->contains(b));
    EXPECT_FALSE(g->contains(X(7)));
    EXPECT_EQ(g->factor(b).keys(), (std::vector<Key>{X(0), X(1)}));
    EXPECT_THROW(g->factor(a), InvalidArgument);
    EXPECT_THROW(g->pose3(X(7)), InvalidArgument);
  }
  EXPECT_DOUBLE_EQ(copy.pose3(X(1)).translation().x(), 2.0);
  EXPECT_DOUBLE_EQ(assigned.pose3(X(1)).translation().x(), 1.0);
  const FactorGraph moved = std::move(copy);
  EXPECT_DOUBLE_EQ(moved.pose3(X(1)).translation().x(), 2.0);
  EXPECT_TRUE(moved.contains(b));
  EXPECT_FALSE(moved.contains(static_cast<FactorId>(99)));
}

TEST(FactorGraph, ObjectiveSumsSquaredResidualsAndAppliesRobustLoss) {
  FactorGraph g;
  g.addPose2(X(0), Pose2(3, 0, 0));
  auto prior = std::make_shared<PriorFactorSE2>(X(0), Pose2(), Matrix3::Identity());
  g.add(prior);
  EXPECT_NEAR(g.objective(), 9.0, 1e-12);
  auto robust = std::make_shared<PriorFactorSE2>(X(0), Pose2(), Matrix3::Identity());
  robust->setLoss(RobustLoss::huber(1.0));
  g.add(robust);
  EXPECT_NEAR(g.objective(), 9.0 + (2.0 * 3.0 - 1.0), 1e-12);
}

// rho' of each loss: 1 inside Huber's scale, scale / |r| beyond it; 1 / (1 + |r|^2 / scale^2) for Cauchy. It is
// the derivative of the objective's rho: checked against a central difference of the objective too.
TEST(RobustLoss, WeightIsTheLossDerivative) {
  EXPECT_EQ(RobustLoss::none().weight(9.0), 1.0);
  EXPECT_EQ(RobustLoss::huber(1.0).weight(0.25), 1.0);
  EXPECT_DOUBLE_EQ(RobustLoss::huber(1.0).weight(4.0), 0.5);
  EXPECT_DOUBLE_EQ(RobustLoss::cauchy(2.0).weight(4.0), 0.5);
  for (const RobustLoss loss : {RobustLoss::huber(1.0), RobustLoss::cauchy(1.0)}) {
    auto objective = [&](double x) {
      FactorGraph g;
      g.addPose2(X(0), Pose2(x, 0, 0));
      auto f = std::make_shared<PriorFactorSE2>(X(0), Pose2(), Matrix3::Identity());
      f->setLoss(loss);
      g.add(f);
      return g.objective();
    };
    const double x = 3.0, h = 1e-5;  // |r|^2 = x^2; d rho / d(x^2) = (d rho / dx) / (2 x)
    EXPECT_NEAR(loss.weight(x * x), (objective(x + h) - objective(x - h)) / (2 * h) / (2 * x), 1e-6);
  }
}

// A square of four poses with one wrong odometry edge and a loop closure: the optimum spreads the error,
// and the result does not depend on how the graph was grown.
TEST(Optimizer, SolvesSmallLoopAndGrowsIncrementally) {
  FactorGraph g;
  for (int i = 0; i < 4; ++i) g.addPose2(X(i), Pose2(i * 0.9, 0.1 * i, 0));
  g.setConstant(X(0));
  const Matrix3 info = Matrix3::Identity();
  Optimizer optimizer(g);
  for (int i = 0; i < 3; ++i) {
    g.emplace<BetweenFactorSE2>(X(i), X(i + 1), Pose2(1, 0, M_PI / 2), info);
    const OptimizationSummary s = optimizer.optimize();
    EXPECT_LT(s.final_cost, 1e-16) << s.toString();  // a chain is always consistent
  }
  g.emplace<BetweenFactorSE2>(X(3), X(0), Pose2(1, 0, M_PI / 2), info);
  const OptimizationSummary s = optimizer.optimize();
  EXPECT_TRUE(s.converged) << s.toString();
  EXPECT_LT(s.final_cost, 1e-16);
  EXPECT_TRUE(g.pose2(X(2)).isApprox(Pose2(1, 1, M_PI), 1e-7)) << g.pose2(X(2));
  EXPECT_TRUE(g.pose2(X(0)).isApprox(Pose2(0, 0, 0), 0));
}

TEST(Optimizer, ReportsEveryIterationToTheProgressCallback) {
  FactorGraph g;
  g.addPose2(X(0), Pose2(3, -1, 0.5));
  g.emplace<PriorFactorSE2>(X(0), Pose2(), Matrix3::Identity());
  OptimizerOptions options;
  std::vector<double> costs;
  options.progress = [&](const IterationProgress& p) { costs.push_back(p.cost); };
  Optimizer optimizer(g, options);
  const OptimizationSummary s = optimizer.optimize();
  ASSERT_FALSE(costs.empty());
  EXPECT_NEAR(costs.front(), s.initial_cost, 1e-12);
  EXPECT_NEAR(costs.back(), s.final_cost, 1e-12);
}

TEST(Optimizer, ReportsCostsAsTheGraphObjective) {
  FactorGraph g;
  g.addPose3(X(0), SE3(SO3::exp(Vector3(0.1, 0, 0)), Vector3(1, 0, 0)));
  g.emplace<PriorFactorSE3>(X(0), SE3(), Matrix6::Identity());
  const double before = g.objective();
  Optimizer optimizer(g);
  const OptimizationSummary s = optimizer.optimize();
  EXPECT_NEAR(s.initial_cost, before, 1e-12);
  EXPECT_NEAR(s.final_cost, g.objective(), 1e-12);
  EXPECT_LT(s.final_cost, 1e-14);
  EXPECT_TRUE(g.pose3(X(0)).isApprox(SE3(), 1e-6));
}

}  // namespace strata

namespace strata {

// A wall seen from several known keyframes: the plane variable moves on its manifold to the wall.
TEST(Optimizer, RecoversAPlaneFromItsObservations) {
  FactorGraph g;
  const Plane3 wall(Vector3(1, 0.2, 0).normalized(), -4.0);
  // Start 17 degrees and 0.5 m away.
  g.addPlane3(P(0), wall.retract(Vector3(0.3, -0.05, 0.5)));
  for (int i = 0; i < 5; ++i) {
    const SE3 pose(SO3::exp(Vector3(0, 0, 0.3 * i)), Vector3(0.5 * i, -0.4 * i, 1.2));
    g.addPose3(X(i), pose);
    g.setConstant(X(i));
    g.emplace<PosePlaneFactor>(X(i), P(0), wall.transformedBy(pose.inverse()), Matrix3::Identity() * 100);
  }
  Optimizer optimizer(g);
  const OptimizationSummary s = optimizer.optimize();
  EXPECT_TRUE(s.converged) << s.toString();
  EXPECT_TRUE(g.plane3(P(0)).isApprox(wall, 1e-6)) << g.plane3(P(0));
}

TEST(Variables, LocalCoordinatesInvertRetract) {
  const double pose[7] = {0.1, -0.2, 0.3, 0.927, 1, 2, 3};
  double unit[7];
  toParameters(pose3FromParameters(pose), unit);
  const double delta6[6] = {0.1, -0.2, 0.05, 0.02, 0.3, -0.1};
  double moved[7], back[6];
  retract(VariableType::Pose3, unit, delta6, moved);
  localCoordinates(VariableType::Pose3, unit, moved, back);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(back[i], delta6[i], 1e-12);
  double plane[4], plane_moved[4], plane_back[3];
  toParameters(Plane3(Vector3(0.2, 0.3, 0.9), 2.0), plane);
  const double delta3[3] = {0.1, -0.05, 0.4};
  retract(VariableType::Plane3, plane, delta3, plane_moved);
  localCoordinates(VariableType::Plane3, plane, plane_moved, plane_back);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(plane_back[i], delta3[i], 1e-12);
}

// Removing a factor (a revised hypothesis) while the Optimizer mirrors the graph: the wrong edge no longer pulls,
// factors added before and after the removal are all in the problem, and a freed variable can be removed.
TEST(Optimizer, MirrorsFactorAndVariableRemovals) {
  FactorGraph g;
  for (int i = 0; i < 3; ++i) g.addPose2(X(i), Pose2(i, 0, 0));
  g.setConstant(X(0));
  const Matrix3 info = Matrix3::Identity();
  Optimizer optimizer(g);
  g.emplace<BetweenFactorSE2>(X(0), X(1), Pose2(1, 0, 0), info);
  const FactorId wrong = g.emplace<BetweenFactorSE2>(X(1), X(2), Pose2(5, 0, 0), info);
  optimizer.optimize();
  EXPECT_NEAR(g.pose2(X(2)).x(), 6, 1e-6);
  g.addPose2(X(3), Pose2(9, 9, 0));
  const FactorId spur = g.emplace<BetweenFactorSE2>(X(2), X(3), Pose2(1, 0, 0), info);
  g.remove(wrong);
  g.emplace<BetweenFactorSE2>(X(1), X(2), Pose2(1, 0, 0), info);
  g.remove(spur);  // never reached the problem
  g.removeVariable(X(3));
  EXPECT_EQ(g.factorCount(), 2u);
  const OptimizationSummary s = optimizer.optimize();
  EXPECT_LT(s.final_cost, 1e-14) << s.toString();
  EXPECT_NEAR(g.pose2(X(2)).x(), 2, 1e-6);
  EXPECT_FALSE(g.contains(X(3)));
  EXPECT_THROW(g.remove(wrong), InvalidArgument);
  EXPECT_THROW(g.removeVariable(X(1)), InvalidArgument);  // still constrained
  EXPECT_THROW(g.removeVariable(X(7)), InvalidArgument);
}

// The variable index: each key's factors in the order they were added, kept as factors come and go.
TEST(FactorGraph, IndexesTheFactorsOfEachVariable) {
  FactorGraph g;
  for (int i = 0; i < 3; ++i) g.addPose2(X(i), Pose2(i, 0, 0));
  const Matrix3 info = Matrix3::Identity();
  const FactorId a = g.emplace<BetweenFactorSE2>(X(0), X(1), Pose2(1, 0, 0), info);
  const FactorId b = g.emplace<BetweenFactorSE2>(X(1), X(2), Pose2(1, 0, 0), info);
  const FactorId c = g.emplace<PriorFactorSE2>(X(1), Pose2(1, 0, 0), info);
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_EQ(g.factorsOf(X(1)), (std::vector<FactorId>{a, b, c}));
  EXPECT_EQ(g.factorsOf(X(2)), (std::vector<FactorId>{b}));
  EXPECT_TRUE(g.factorsOf(X(9)).empty());
  g.remove(b);
  EXPECT_EQ(g.factorsOf(X(1)), (std::vector<FactorId>{a, c}));
  EXPECT_TRUE(g.factorsOf(X(2)).empty());
  EXPECT_FALSE(g.contains(b));
  EXPECT_THROW(g.factor(b), InvalidArgument);
  EXPECT_EQ(g.factor(c).keys(), (std::vector<Key>{X(1)}));
  std::vector<FactorId> order;
  for (const auto& [id, f] : g.factors()) order.push_back(id);
  EXPECT_EQ(order, (std::vector<FactorId>{a, c}));
  g.removeVariable(X(2));  // nothing uses it now
  EXPECT_FALSE(g.contains(X(2)));
}

// A factor replaced in the graph (a revised weight) is what a live Optimizer evaluates from its next solve on;
// a replacement on other variables is refused.
TEST(Optimizer, FollowsAReplacedFactor) {
  FactorGraph g;
  g.addPose2(X(0), Pose2());
  g.addPose2(X(1), Pose2(1, 0, 0));
  g.setConstant(X(0));
  Optimizer optimizer(g);
  g.emplace<BetweenFactorSE2>(X(0), X(1), Pose2(1, 0, 0), Matrix3::Identity());
  const FactorId pull = g.emplace<PriorFactorSE2>(X(1), Pose2(3, 0, 0), Matrix3::Identity());
  optimizer.optimize();
  EXPECT_NEAR(g.pose2(X(1)).x(), 2, 1e-3);  // halfway: equal weights
  g.replace(pull, std::make_shared<PriorFactorSE2>(X(1), Pose2(3, 0, 0), Matrix3::Identity() * 1e-6));
  optimizer.optimize();
  EXPECT_NEAR(g.pose2(X(1)).x(), 1, 1e-3);  // the prior weighs (almost) nothing now
  EXPECT_THROW(g.replace(pull, std::make_shared<PriorFactorSE2>(X(0), Pose2(), Matrix3::Identity())), InvalidArgument);
  auto robust = std::make_shared<PriorFactorSE2>(X(1), Pose2(3, 0, 0), Matrix3::Identity());
  robust->setLoss(RobustLoss::huber(1.0));
  EXPECT_THROW(g.replace(pull, robust), InvalidArgument);  // another loss: not the same factor
  // Replaced before the optimizer saw it, then removed: the problem never holds it.
  const FactorId late = g.emplace<PriorFactorSE2>(X(1), Pose2(9, 0, 0), Matrix3::Identity());
  g.replace(late, std::make_shared<PriorFactorSE2>(X(1), Pose2(8, 0, 0), Matrix3::Identity()));
  g.remove(late);
  optimizer.optimize();
  EXPECT_NEAR(g.pose2(X(1)).x(), 1, 1e-3);
}

TEST(FactorGraph, StoresPointsAndScalars) {
  FactorGraph g;
  g.addPoint3(R(0), Vector3(1, 2, 3));
  g.addScalar(F(0), 1.5);
  g.setPoint3(R(0), Vector3(4, 5, 6));
  g.setScalar(F(0), 2.5);
  EXPECT_EQ(g.point3(R(0)), Vector3(4, 5, 6));
  EXPECT_EQ(g.scalar(F(0)), 2.5);
  EXPECT_EQ(g.type(R(0)), VariableType::Point3);
  EXPECT_THROW(g.point3(F(0)), InvalidArgument);
}

}  // namespace strata
