#include "strata/graph/linear_prior_factor.h"

#include <gtest/gtest.h>

#include "factor_testing.h"
#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/local_optimizer.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/prior_factor.h"

namespace strata {
namespace {

std::vector<double> parametersOf(const Plane3& plane) {
  std::vector<double> x(4);
  toParameters(plane, x.data());
  return x;
}

std::vector<double> parametersOf(const Vector3& point) { return {point.x(), point.y(), point.z()}; }

TEST(LinearPriorFactor, ResidualIsTheOffsetAtItsLinearizationAndKnownAwayFromIt) {
  const Vector3 x0(1, 2, 3);
  const MatrixX W = MatrixX::Identity(3, 3) * 2.0;
  const VectorX r0 = VectorX::Constant(3, 0.5);
  const LinearPriorFactor point(L(0), VariableType::Point3, x0.data(), W, r0);
  EXPECT_NEAR((testing::residualAt(point, {parametersOf(x0)}) - r0).norm(), 0, 1e-12);
  const Vector3 moved = x0 + Vector3(0.1, -0.2, 0);
  EXPECT_NEAR((testing::residualAt(point, {parametersOf(moved)}) - (r0 + 2.0 * Vector3(0.1, -0.2, 0))).norm(), 0,
              1e-12);
  const SE3 pose(SO3::exp(Vector3(0.1, -0.2, 0.3)), Vector3(1, 2, 3));
  const std::vector<double> p0 = testing::parametersOf(pose);
  const LinearPriorFactor on_pose(X(0), VariableType::Pose3, p0.data(), MatrixX::Identity(6, 6), VectorX::Zero(6));
  EXPECT_NEAR(testing::residualAt(on_pose, {p0}).norm(), 0, 1e-12);
  // A step xi from the linearization point is the residual with W = I.
  Vector6 xi;
  xi << 0.05, -0.02, 0.01, 0.02, 0.0, -0.03;
  EXPECT_NEAR((testing::residualAt(on_pose, {testing::parametersOf(pose * SE3::exp(xi))}) - xi).norm(), 0, 1e-12);
}

TEST(LinearPriorFactor, JacobiansMatchNumericalDifferentiation) {
  Rng rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    const SE3 pose(SO3::exp(rng.normal3(0.5)), rng.normal3(2.0));
    const SE3 away = pose * SE3(SO3::exp(rng.normal3(0.1)), rng.normal3(0.2));
    const std::vector<double> p0 = testing::parametersOf(pose);
    const LinearPriorFactor on_pose(X(0), VariableType::Pose3, p0.data(), MatrixX::Random(6, 6), VectorX::Random(6));
    EXPECT_LT(testing::jacobianError(on_pose, {testing::parametersOf(away)}), 1e-6);
    const Plane3 plane(rng.normal3(1.0), rng.uniform(-3, 3));
    const std::vector<double> q0 = parametersOf(plane);
    const LinearPriorFactor on_plane(P(0), VariableType::Plane3, q0.data(), MatrixX::Random(2, 3), VectorX::Random(2));
    EXPECT_LT(testing::jacobianError(on_plane, {parametersOf(plane.retract(rng.normal3(0.1)))}), 1e-6);
    const Vector3 point = rng.normal3(3.0);
    const LinearPriorFactor on_point(L(0), VariableType::Point3, point.data(), MatrixX::Random(3, 3),
                                     VectorX::Random(3));
    EXPECT_LT(testing::jacobianError(on_point, {parametersOf(Vector3(point + rng.normal3(0.5)))}), 1e-6);
  }
}

TEST(LinearPriorFactor, RefusesSizesThatDisagree) {
  const Vector3 x0(0, 0, 0);
  EXPECT_THROW(LinearPriorFactor(L(0), VariableType::Point3, x0.data(), MatrixX::Identity(3, 2), VectorX::Zero(3)),
               InvalidArgument);
  EXPECT_THROW(LinearPriorFactor(L(0), VariableType::Point3, x0.data(), MatrixX::Identity(3, 3), VectorX::Zero(2)),
               InvalidArgument);
  EXPECT_THROW(LinearPriorFactor(L(0), VariableType::Point3, x0.data(), MatrixX(0, 3), VectorX(0)), InvalidArgument);
}

// Twenty keyframes that left the window (held) and three in it, odometry between them, three walls each keyframe
// measures (2 cm, 1 degree); the estimate starts off the truth.
struct Walls {
  FactorGraph graph;
  std::vector<FactorId> held_views;
};

Walls walls(std::uint64_t seed, bool robust) {
  Rng rng(seed);
  Walls w;
  const std::vector<Plane3> truth = {Plane3(Vector3(1, 0, 0), -4), Plane3(Vector3(0, 1, 0), -3),
                                     Plane3(Vector3(0.6, -0.8, 0), 2)};
  std::vector<SE3> poses;
  for (int k = 0; k < 23; ++k) {
    poses.emplace_back(SO3::exp(Vector3(0, 0, 0.1 * k)), Vector3(0.1 * k, 0.05 * k, 0));
    const Vector3 dt = rng.normal3(0.02), dr = rng.normal3(0.005);  // GCC's order
    w.graph.addPose3(X(k), poses.back() * SE3(SO3::exp(dr), dt));
    if (k < 20) w.graph.setConstant(X(k));
  }
  for (int k = 20; k < 23; ++k) {
    const Vector3 dt = rng.normal3(0.01), dr = rng.normal3(0.002);  // GCC's order
    const SE3 odometry = poses[k - 1].inverse() * poses[k] * SE3(SO3::exp(dr), dt);
    w.graph.emplace<BetweenFactorSE3>(X(k - 1), X(k), odometry, Matrix6::Identity() * 1e4);
  }
  for (std::size_t j = 0; j < truth.size(); ++j) {
    w.graph.addPlane3(P(j), truth[j].retract(rng.normal3(0.02)));
    for (int k = 0; k < 23; ++k) {
      // Drawn last first, the order GCC gives a constructor's arguments (core/random.h's normal3).
      const double distance = rng.normal(0, 0.02), tilt_b = rng.normal(0, 0.017), tilt_a = rng.normal(0, 0.017);
      const Plane3 seen = truth[j].transformedBy(poses[k].inverse()).retract(Vector3(tilt_a, tilt_b, distance));
      auto view = std::make_shared<PosePlaneFactor>(X(k), P(j), seen, Matrix3::Identity() * 2500);
      if (robust) view->setLoss(RobustLoss::huber(1.0));
      const FactorId id = w.graph.add(view);
      if (k < 20) w.held_views.push_back(id);
    }
  }
  return w;
}

// With the held views of each wall as one prior, a local solve lands where the full one does: the walls' views are
// nearly linear in the wall over the solve's steps. With robust losses the prior keeps their weights at the solve's
// start (Huber at one sigma here, so that a third of the views are down-weighted): one solve lands a millimetre or two
// away, and the next solves, one per keyframe in a mapper and each linearizing again where the last one stopped,
// close in on the full problem's optimum, the same fixed point.
TEST(LinearPrior, LocalSolvesWithHeldPriorsLandWhereTheFullOneDoes) {
  for (bool robust : {false, true}) {
    Walls full = walls(3, robust), collapsed = walls(3, robust);
    OptimizerOptions options;
    options.max_iterations = 20;
    LocalOptimizer(full.graph, options).optimize();
    LocalOptimizer with_priors(collapsed.graph, options);
    with_priors.setHeldPriors(4);
    for (int solve = 0; solve < (robust ? 6 : 1); ++solve) with_priors.optimize();
    for (int j = 0; j < 3; ++j) {
      EXPECT_LT(full.graph.plane3(P(j)).localCoordinates(collapsed.graph.plane3(P(j))).norm(), 1e-4) << robust;
      EXPECT_GT(full.graph.plane3(P(j)).localCoordinates(walls(3, robust).graph.plane3(P(j))).norm(), 1e-3);
    }
    for (int k = 20; k < 23; ++k) {
      EXPECT_LT((full.graph.pose3(X(k)).translation() - collapsed.graph.pose3(X(k)).translation()).norm(), 1e-4);
    }
  }
}

// Variables the predicate refuses keep their factors: with every wall refused, the solve is the full one.
TEST(LinearPrior, OnlyTheVariablesAcceptedAreSummarized) {
  Walls full = walls(6, false), refused = walls(6, false);
  OptimizerOptions options;
  options.max_iterations = 20;
  LocalOptimizer(full.graph, options).optimize();
  LocalOptimizer with_priors(refused.graph, options);
  with_priors.setHeldPriors(4, [](Key key) { return key.layer() != Layer::Plane; });
  with_priors.optimize();
  for (int j = 0; j < 3; ++j) {
    const std::vector<double> a(full.graph.parameters(P(j)), full.graph.parameters(P(j)) + 4);
    const std::vector<double> b(refused.graph.parameters(P(j)), refused.graph.parameters(P(j)) + 4);
    EXPECT_EQ(a, b);
  }
}

// The prior's gradient and information at its linearization point are the factors' Gauss-Newton ones.
TEST(LinearPrior, IsTheFactorsGaussNewtonModel) {
  Walls w = walls(4, false);
  std::vector<FactorId> of_wall;
  for (FactorId id : w.held_views)
    if (w.graph.factor(id).keys()[1] == P(1)) of_wall.push_back(id);
  const auto prior = linearPrior(w.graph, P(1), of_wall);
  ASSERT_TRUE(prior);
  Matrix3 H = Matrix3::Zero();
  Vector3 g = Vector3::Zero();
  for (FactorId id : of_wall) {
    const Factor& f = w.graph.factor(id);
    const double* values[2] = {w.graph.parameters(f.keys()[0]), w.graph.parameters(f.keys()[1])};
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> J;
    double* jacobians[2] = {nullptr, J.data()};
    Vector3 r;
    ASSERT_TRUE(f.evaluate(values, r.data(), jacobians));
    H += J.transpose() * J;
    g += J.transpose() * r;
  }
  const double* at[1] = {w.graph.parameters(P(1))};
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Jp(prior->residualDimension(), 3);
  VectorX rp(prior->residualDimension());
  double* jacobians[1] = {Jp.data()};
  ASSERT_TRUE(prior->evaluate(at, rp.data(), jacobians));
  EXPECT_LT((Matrix3(Jp.transpose() * Jp) - H).norm(), 1e-6 * H.norm());
  EXPECT_LT((Vector3(Jp.transpose() * rp) - g).norm(), 1e-6 * g.norm() + 1e-9);
}

TEST(LinearPrior, RefusesAFactorOffTheVariableAndSaysNothingWithoutFactors) {
  Walls w = walls(5, false);
  EXPECT_THROW(linearPrior(w.graph, P(0), {w.held_views.back()}), InvalidArgument);  // a view of P(2)
  EXPECT_EQ(linearPrior(w.graph, P(0), {}), nullptr);
}

}  // namespace
}  // namespace strata
