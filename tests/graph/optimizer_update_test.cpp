// Optimizer::update: a problem kept up with the graph as it grows, the way the mapper keeps its global one.
#include <gtest/gtest.h>

#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/prior_factor.h"
#include "strata/graph/reprojection_factor.h"

namespace strata {
namespace {

// Keyframes 0..poses-1 one metre apart along x, looking along x (camera z forward); landmarks ahead of them on a
// grid, each seen by every keyframe. Odometry exact, pixels exact; the initial values are off by noise.
struct SmallBundle {
  FactorGraph graph;
  std::vector<SE3> true_poses;
  std::vector<Vector3> true_points;
};

SE3 truePose(int k) { return SE3(SO3(), Vector3(k, 0, 0)); }

SmallBundle bundle(int poses, int points, std::uint64_t seed) {
  SmallBundle b;
  Rng rng(seed);
  const PinholeCamera camera;
  SE3 T_body_camera;  // camera z along body x, camera x along body -y, camera y along body -z
  {
    Matrix3 R;
    R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    T_body_camera = SE3(SO3::fromMatrix(R), Vector3::Zero());
  }
  Matrix6 info = 1e4 * Matrix6::Identity();
  for (int k = 0; k < poses; ++k) {
    b.true_poses.push_back(truePose(k));
    Vector6 noise;
    for (int i = 0; i < 6; ++i) noise[i] = k == 0 ? 0 : 0.02 * rng.normal();
    b.graph.addPose3(X(k), truePose(k) * SE3::exp(noise));
    if (k == 0) b.graph.emplace<PriorFactorSE3>(X(0), truePose(0), info);
    if (k > 0) b.graph.emplace<BetweenFactorSE3>(X(k - 1), X(k), truePose(k - 1).between(truePose(k)), info);
  }
  for (int j = 0; j < points; ++j) {
    // Off the line of travel, where a point's depth would be unobservable.
    const Vector3 p(poses + 4 + (j % 3), -1.5 + j % 5, -0.5 + j / 5 % 3);
    b.true_points.push_back(p);
    b.graph.addPoint3(L(j), p + 0.1 * Vector3(rng.normal(), rng.normal(), rng.normal()));
    for (int k = 0; k < poses; ++k) {
      const Vector3 p_c = (truePose(k) * T_body_camera).inverse() * p;
      b.graph.emplace<ReprojectionFactor>(X(k), L(j), camera.project(p_c), camera, T_body_camera);
    }
  }
  return b;
}

void expectSameMap(const FactorGraph& a, const FactorGraph& b, int poses, int points, double tolerance) {
  for (int k = 0; k < poses; ++k) {
    EXPECT_LE((a.pose3(X(k)).translation() - b.pose3(X(k)).translation()).norm(), tolerance) << k;
  }
  for (int j = 0; j < points; ++j) EXPECT_LE((a.point3(L(j)) - b.point3(L(j))).norm(), tolerance) << j;
}

}  // namespace

// A mapper calls update() after every keyframe and optimize() at the end: the same map as one optimize() of the
// whole graph, bit for bit.
TEST(OptimizerUpdate, KeepingUpWithTheGraphGivesTheSameSolveAsBuildingItAtOnce) {
  SmallBundle all = bundle(6, 20, 11);
  FactorGraph grown;
  OptimizerOptions o;
  o.linear_solver = OptimizerOptions::LinearSolver::SparseSchur;
  Optimizer incremental(grown, o);
  // The same variables and factors in the same order, synced one factor at a time.
  for (Key key : all.graph.keys()) {
    if (key.layer() == Layer::Pose) grown.addPose3(key, all.graph.pose3(key));
    else grown.addPoint3(key, all.graph.point3(key));
  }
  for (const auto& [id, factor] : all.graph.factors()) {
    grown.add(factor);
    incremental.update();
  }
  const OptimizationSummary a = Optimizer(all.graph, o).optimize();
  const OptimizationSummary b = incremental.optimize();
  ASSERT_TRUE(a.converged) << a.toString();
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.final_cost, b.final_cost);
  expectSameMap(grown, all.graph, 6, 20, 0);
  // The measurements are exact: the truth.
  for (int j = 0; j < 20; ++j) EXPECT_LT((grown.point3(L(j)) - all.true_points[j]).norm(), 1e-6) << j;
}

// Changes after an update() (a factor removed, one replaced) reach the problem at the next one.
TEST(OptimizerUpdate, FollowsRemovalsAndReplacementsAfterAnUpdate) {
  SmallBundle b = bundle(4, 10, 13), reference = bundle(4, 10, 13);
  Optimizer optimizer(b.graph);
  optimizer.update();
  const Matrix6 info = 1e4 * Matrix6::Identity();
  const SE3 wrong(SO3(), Vector3(0.5, 0, 0));  // the odometry from 1 to 2 measured 0.5 m too long, then corrected
  const FactorId odometry = b.graph.factorsOf(X(2)).front();
  b.graph.replace(odometry, std::make_shared<BetweenFactorSE3>(X(1), X(2), truePose(1).between(truePose(2)) * wrong,
                                                               info));
  const FactorId extra = b.graph.emplace<BetweenFactorSE3>(X(2), X(3), truePose(2).between(truePose(3)) * wrong, info);
  optimizer.update();
  b.graph.replace(odometry, std::make_shared<BetweenFactorSE3>(X(1), X(2), truePose(1).between(truePose(2)), info));
  b.graph.remove(extra);
  ASSERT_TRUE(optimizer.optimize().converged);
  ASSERT_TRUE(Optimizer(reference.graph).optimize().converged);
  expectSameMap(b.graph, reference.graph, 4, 10, 1e-9);
}

}  // namespace strata
