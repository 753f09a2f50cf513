#include "strata/graph/local_optimizer.h"

#include <gtest/gtest.h>

#include "strata/graph/between_factor.h"
#include "strata/graph/optimizer.h"

namespace strata {
namespace {

// A ring of n poses with noisy odometry and a loop closure, starting off the optimum; poses below `held` constant.
FactorGraph ring(int n, int held) {
  FactorGraph g;
  const Matrix3 info = Matrix3::Identity();
  const Pose2 step(1, 0, 2 * M_PI / n);
  Pose2 p;
  for (int i = 0; i < n; ++i) {
    g.addPose2(X(i), Pose2(p.x() + 0.05 * i, p.y(), p.theta() + 0.01 * i));
    p = p * step;
  }
  for (int i = 0; i + 1 < n; ++i) g.emplace<BetweenFactorSE2>(X(i), X(i + 1), step, info);
  g.emplace<BetweenFactorSE2>(X(n - 1), X(0), step, info);
  for (int i = 0; i < held; ++i) g.setConstant(X(i));
  return g;
}

}  // namespace

TEST(FactorGraph, KeepsItsFreeKeysAsTheFlagsChange) {
  FactorGraph g;
  g.addPose2(X(0), Pose2());
  g.addPose2(X(1), Pose2());
  EXPECT_EQ(g.freeKeys(), (std::set<Key>{X(0), X(1)}));
  g.setConstant(X(0));
  EXPECT_EQ(g.freeKeys(), (std::set<Key>{X(1)}));
  g.setConstant(X(0), false);
  g.setConstant(X(1));
  EXPECT_EQ(g.freeKeys(), (std::set<Key>{X(0)}));
  g.removeVariable(X(0));
  EXPECT_TRUE(g.freeKeys().empty());
}

// The local problem is the same optimization as the whole graph's with the same constants: the same poses, and its
// costs are those of the factors that touch a free pose only.
TEST(LocalOptimizer, ReachesTheWholeProblemsSolutionWithTheSameConstants) {
  FactorGraph whole = ring(40, 30), local = ring(40, 30);
  const OptimizationSummary w = Optimizer(whole).optimize();
  const OptimizationSummary l = LocalOptimizer(local).optimize();
  ASSERT_TRUE(w.converged) << w.toString();
  ASSERT_TRUE(l.converged) << l.toString();
  for (int i = 0; i < 40; ++i) {
    EXPECT_TRUE(local.pose2(X(i)).isApprox(whole.pose2(X(i)), 1e-9)) << i;
  }
  for (int i = 0; i < 30; ++i) EXPECT_TRUE(local.pose2(X(i)).isApprox(ring(40, 30).pose2(X(i)), 0)) << i;
  // The 29 edges among held poses are outside the local problem; their cost is the whole objective's rest.
  EXPECT_LT(l.final_cost, w.final_cost);
  double held_cost = 0;
  for (const auto& [id, f] : local.factors()) {
    if (local.isConstant(f->keys()[0]) && local.isConstant(f->keys()[1])) held_cost += factorObjective(local, *f);
  }
  EXPECT_GT(held_cost, 0);
  EXPECT_NEAR(l.final_cost + held_cost, local.objective(), 1e-9 * local.objective());
}

// The dense Schur complement (bundle adjustments) solves the same problem as sparse Cholesky.
class SchurSolver : public ::testing::TestWithParam<OptimizerOptions::LinearSolver> {};

TEST_P(SchurSolver, ReachesTheSparseCholeskySolution) {
  FactorGraph sparse = ring(40, 1), schur = ring(40, 1);
  OptimizerOptions o;
  o.linear_solver = GetParam();
  ASSERT_TRUE(Optimizer(sparse).optimize().converged);
  const OptimizationSummary s = Optimizer(schur, o).optimize();
  ASSERT_TRUE(s.converged) << s.toString();
  for (int i = 0; i < 40; ++i) EXPECT_TRUE(schur.pose2(X(i)).isApprox(sparse.pose2(X(i)), 1e-8)) << i;
}

INSTANTIATE_TEST_SUITE_P(Optimizer, SchurSolver,
                         ::testing::Values(OptimizerOptions::LinearSolver::DenseSchur,
                                           OptimizerOptions::LinearSolver::SparseSchur),
                         [](const auto& p) {
                           return p.param == OptimizerOptions::LinearSolver::DenseSchur ? "Dense" : "Sparse";
                         });

TEST(LocalOptimizer, WithNothingFreeChangesNothing) {
  FactorGraph g = ring(10, 10);
  const OptimizationSummary s = LocalOptimizer(g).optimize();
  EXPECT_TRUE(s.converged);
  EXPECT_EQ(s.iterations, 0);
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(g.pose2(X(i)).isApprox(ring(10, 10).pose2(X(i)), 0));
}

}  // namespace strata
