#include "strata/graph/pose_graph_optimizer.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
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

TEST(PoseGraphOptimizer, ParsesObjectiveAndInitializationNames) {
  EXPECT_EQ(parseObjective("sesync"), Objective::SeSync);
  EXPECT_EQ(parseInitialization("odometry"), Initialization::Odometry);
  EXPECT_THROW(parseObjective("gn"), InvalidArgument);
  EXPECT_THROW(parseInitialization("random"), InvalidArgument);
}

}  // namespace strata
