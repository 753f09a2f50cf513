#include "strata/graph/pose_graph_optimizer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/synthetic_pose_graph.h"

namespace strata {
namespace {

SyntheticPoseGraph smallSphere(double noise_scale) {
  SphereOptions o;
  o.rings = 6;
  o.poses_per_ring = 12;
  o.radius = 10;
  o.translation_sigma *= noise_scale;
  o.rotation_sigma *= noise_scale;
  o.seed = 9;
  return makeSpherePoseGraph(o);
}

// A 2-D ring of poses with noisy odometry and a few noisy loops between poses of neighbouring laps.
PoseGraph2D noisyRing2D(int laps, int per_lap, std::uint64_t seed) {
  Rng rng(seed);
  PoseGraph2D g;
  PoseEstimates<Pose2> truth;
  const int n = laps * per_lap;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / per_lap;
    const double r = 10 + 0.5 * (i / per_lap);
    truth[i] = Pose2(r * std::cos(a), r * std::sin(a), a + M_PI / 2);
  }
  auto measure = [&](int i, int j) {
    const Pose2 z = truth.at(i).between(truth.at(j));
    g.edges.push_back({static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j),
                       Pose2(z.x() + rng.normal(0, 0.05), z.y() + rng.normal(0, 0.05), z.theta() + rng.normal(0, 0.01)),
                       Vector3(400, 400, 10000).asDiagonal()});
  };
  for (int i = 0; i + 1 < n; ++i) measure(i, i + 1);
  for (int i = 0; i + per_lap < n; i += 3) measure(i, i + per_lap);
  return g;
}

}  // namespace

TEST(PoseGraphOptimizer, NoiselessSphereReachesZeroAndTheTruth) {
  SyntheticPoseGraph s = smallSphere(1.0);
  for (auto& e : s.graph.edges) e.measurement = s.ground_truth.at(e.from).between(s.ground_truth.at(e.to));
  // Start away from the truth: the odometry chain of the noisy graph.
  for (Objective objective : {Objective::Chi2, Objective::SeSync}) {
    PoseGraphOptions options;
    options.objective = objective;
    options.initialization = Initialization::File;
    const auto r = optimizePoseGraph(s.graph, options);
    EXPECT_GT(r.summary.initial_cost, 1.0);
    EXPECT_LT(r.summary.final_cost, 1e-12) << toString(objective);
    for (const auto& [id, pose] : s.ground_truth) EXPECT_TRUE(r.poses.at(id).isApprox(pose, 1e-6)) << id;
  }
}

// The SE-Sync objective's optimum from the chordal initialization equals the one reached from the ground truth,
// and its reported costs agree with an independent evaluation.
TEST(PoseGraphOptimizer, SeSyncFromChordalMatchesOptimumFromTruth) {
  const SyntheticPoseGraph s = smallSphere(3.0);
  PoseGraphOptions options;
  options.objective = Objective::SeSync;
  const auto from_chordal = optimizePoseGraph(s.graph, options);
  PoseGraph3D truth_init = s.graph;
  truth_init.poses = s.ground_truth;
  options.initialization = Initialization::File;
  const auto from_truth = optimizePoseGraph(truth_init, options);
  EXPECT_TRUE(from_chordal.summary.converged) << from_chordal.summary.toString();
  EXPECT_NEAR(from_chordal.sesync_cost, from_truth.sesync_cost, 1e-8 * from_truth.sesync_cost);
  EXPECT_NEAR(evaluateObjective(s.graph, Objective::SeSync, from_chordal.poses), from_chordal.sesync_cost,
              1e-9 * from_chordal.sesync_cost);
  EXPECT_NEAR(evaluateObjective(s.graph, Objective::Chi2, from_chordal.poses), from_chordal.chi2,
              1e-9 * from_chordal.chi2);
}

TEST(PoseGraphOptimizer, Chi2FromChordalIsNoWorseThanFromOdometry) {
  const SyntheticPoseGraph s = smallSphere(3.0);
  PoseGraphOptions options;
  const auto chordal = optimizePoseGraph(s.graph, options);
  options.initialization = Initialization::Odometry;
  const auto odometry = optimizePoseGraph(s.graph, options);
  EXPECT_LE(chordal.chi2, odometry.chi2 * (1 + 1e-9));
  EXPECT_LT(chordal.chi2, chordal.summary.initial_cost);
}

TEST(PoseGraphOptimizer, SeSyncRejectsNonPositiveWeights) {
  PoseGraph2D g;
  Matrix3 info = Matrix3::Identity();
  info(2, 2) = -1;
  g.edges.push_back({0, 1, Pose2(1, 0, 0), info, 7});
  PoseGraphOptions options;
  options.objective = Objective::SeSync;
  try {
    optimizePoseGraph(g, options);
    FAIL() << "expected an error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("line 7"), std::string::npos) << e.what();
  }
  options.objective = Objective::Chi2;  // chi2 repairs the matrix instead
  EXPECT_NO_THROW(optimizePoseGraph(g, options));
}

// The generator's information matrices match its noise: chi2 at the truth is about the number of residuals, and
// the optimum explains the data at least as well as the truth while lying much closer to it than odometry.
TEST(PoseGraphOptimizer, SyntheticNoiseMatchesInformationAndOptimumBeatsOdometry) {
  SphereOptions o;
  o.rings = 10;
  o.poses_per_ring = 30;
  o.seed = 4;
  const SyntheticPoseGraph s = makeSpherePoseGraph(o);
  const double residuals = 6.0 * s.graph.edges.size();
  const double chi2_truth = evaluateObjective(s.graph, Objective::Chi2, s.ground_truth);
  EXPECT_NEAR(chi2_truth / residuals, 1.0, 0.1);
  const auto r = optimizePoseGraph(s.graph, PoseGraphOptions{});
  EXPECT_LT(r.chi2, chi2_truth);
  auto rmse = [&](const PoseEstimates<SE3>& poses) {
    double sum = 0;
    for (const auto& [id, p] : s.ground_truth) sum += (poses.at(id).translation() - p.translation()).squaredNorm();
    return std::sqrt(sum / s.ground_truth.size());
  };
  EXPECT_LT(rmse(r.poses), 0.2 * rmse(s.graph.poses));
}

// Gauss-Newton (the default) and Levenberg-Marquardt find the same minimum, 3-D and 2-D, in both objectives,
// and Gauss-Newton gets there on its own in fewer iterations.
template <class PoseT>
void expectSameOptimum(const PoseGraph<PoseT>& graph, Initialization initialization) {
  for (Objective objective : {Objective::Chi2, Objective::SeSync}) {
    PoseGraphOptions options;
    options.objective = objective;
    options.initialization = initialization;
    const auto gn = optimizePoseGraph(graph, options);
    options.solver = PoseGraphSolver::LevenbergMarquardt;
    const auto lm = optimizePoseGraph(graph, options);
    ASSERT_TRUE(gn.summary.converged) << gn.summary.toString();
    EXPECT_EQ(gn.summary.message.find("then Levenberg-Marquardt"), std::string::npos) << gn.summary.message;
    EXPECT_NEAR(gn.summary.final_cost, lm.summary.final_cost, 1e-8 * lm.summary.final_cost) << toString(objective);
    EXPECT_NEAR(gn.summary.final_cost, evaluateObjective(graph, objective, gn.poses), 1e-9 * gn.summary.final_cost);
    EXPECT_LE(gn.summary.iterations, lm.summary.iterations) << toString(objective);
    for (const auto& [id, pose] : lm.poses) {
      EXPECT_LT((gn.poses.at(id).translation() - pose.translation()).norm(), 1e-5) << id;
    }
  }
}

TEST(PoseGraphOptimizer, GaussNewtonAndLevenbergMarquardtReachTheSameOptimum) {
  expectSameOptimum(smallSphere(3.0).graph, Initialization::Chordal);
  expectSameOptimum(smallSphere(3.0).graph, Initialization::Odometry);
  expectSameOptimum(noisyRing2D(3, 40, 5), Initialization::Chordal);
  expectSameOptimum(noisyRing2D(3, 40, 5), Initialization::Odometry);
}

TEST(PoseGraphOptimizer, GaussNewtonReportsEveryIteration) {
  PoseGraphOptions options;
  std::vector<IterationProgress> seen;
  options.optimizer.progress = [&](const IterationProgress& p) { seen.push_back(p); };
  const auto r = optimizePoseGraph(smallSphere(3.0).graph, options);
  ASSERT_EQ(static_cast<int>(seen.size()), r.summary.iterations);
  EXPECT_EQ(seen.back().iteration, r.summary.iterations);
  EXPECT_NEAR(seen.back().cost, r.summary.final_cost, 1e-9 * r.summary.final_cost);
}

// A second component with no pose held fixed leaves the normal equations singular: Gauss-Newton hands over to
// Levenberg-Marquardt, whose damping copes, and the answer is still the minimum (zero: the data are exact).
TEST(PoseGraphOptimizer, GaussNewtonHandsOverWhenTheGaugeIsFree) {
  PoseGraph2D g;
  const Matrix3 info = Matrix3::Identity();
  g.edges.push_back({0, 1, Pose2(1, 0, 0.1), info});
  g.edges.push_back({1, 2, Pose2(1, 0, 0.1), info});
  g.edges.push_back({10, 11, Pose2(0, 1, -0.2), info});
  g.fixed = {0};
  for (std::uint64_t id : {0, 1, 2, 10, 11}) g.poses[id] = Pose2(0.1 * id, 0, 0);
  PoseGraphOptions options;
  options.initialization = Initialization::File;
  const auto r = optimizePoseGraph(g, options);
  EXPECT_NE(r.summary.message.find("then Levenberg-Marquardt"), std::string::npos) << r.summary.message;
  EXPECT_LT(r.summary.final_cost, 1e-12) << r.summary.toString();
  EXPECT_TRUE(r.poses.at(0).isApprox(Pose2(0, 0, 0), 0));
}

// A pose that no edge touches keeps its estimate.
TEST(PoseGraphOptimizer, GaussNewtonLeavesAPoseWithoutEdgesWhereItIs) {
  PoseGraph2D g = noisyRing2D(2, 20, 3);
  g.poses = PoseEstimates<Pose2>();
  PoseGraphOptions options;
  options.initialization = Initialization::Odometry;
  const auto expected = optimizePoseGraph(g, options);
  g.poses = expected.poses;
  g.poses[1000] = Pose2(3, 4, 0.5);
  options.initialization = Initialization::File;
  const auto r = optimizePoseGraph(g, options);
  ASSERT_TRUE(r.summary.converged) << r.summary.toString();
  EXPECT_TRUE(r.poses.at(1000).isApprox(Pose2(3, 4, 0.5), 0));
  EXPECT_NEAR(r.chi2, expected.chi2, 1e-9 * expected.chi2);
}

TEST(PoseGraphOptimizer, ParsesObjectiveAndInitializationNames) {
  EXPECT_EQ(parseObjective("sesync"), Objective::SeSync);
  EXPECT_EQ(parseInitialization("odometry"), Initialization::Odometry);
  EXPECT_EQ(parsePoseGraphSolver("gn"), PoseGraphSolver::GaussNewton);
  EXPECT_EQ(parsePoseGraphSolver("lm"), PoseGraphSolver::LevenbergMarquardt);
  EXPECT_THROW(parseObjective("gn"), InvalidArgument);
  EXPECT_THROW(parseInitialization("random"), InvalidArgument);
  EXPECT_THROW(parsePoseGraphSolver("dogleg"), InvalidArgument);
}

}  // namespace strata
