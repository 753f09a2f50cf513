// GNC over the loop closures: on graphs with known wrong loops (random pairs with random relative poses, and groups
// of mutually consistent ones) it rejects every one of them, keeps 95% of the true loops or more (a true loop whose chi2 lies near the 99% quantile may go
// too: truncated least squares cannot tell it from an outlier), and lands within 1% of the trajectory's radius of
// the outlier-free optimum, where plain least squares is pulled far off; the truncated least-squares weight at its
// known values; bad options are refused.
#include "strata/graph/robust_pose_graph.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/outlier_loops.h"
#include "strata/graph/synthetic_pose_graph.h"

namespace strata {
namespace {

SyntheticPoseGraph sphere() {
  SphereOptions o;
  o.rings = 6;
  o.poses_per_ring = 12;
  o.radius = 10;
  o.seed = 5;
  return makeSpherePoseGraph(o);
}

// Wrong loops added to the graph (outlier_loops.h) as `fraction` of its loop closures; their indices.
std::set<std::size_t> corrupt(PoseGraph3D& g, const PoseEstimates<SE3>& reference, double fraction,
                              std::uint64_t seed, int group_size = 1) {
  OutlierLoopOptions o;
  o.fraction = fraction;
  o.seed = seed;
  o.group_size = group_size;
  CorruptedPoseGraph<SE3> c = addOutlierLoops(g, reference, o);
  g = std::move(c.graph);
  return {c.outliers.begin(), c.outliers.end()};
}

// Every outlier rejected, and at most 5% of the other suspect edges (the 99% quantile on a small graph).
void expectRejected(const std::vector<std::size_t>& rejected, const std::set<std::size_t>& outliers,
                    std::size_t inliers) {
  const std::set<std::size_t> r(rejected.begin(), rejected.end());
  for (std::size_t o : outliers) EXPECT_TRUE(r.count(o)) << "outlier edge " << o << " kept";
  std::size_t inliers_rejected = 0;
  for (std::size_t e : r) inliers_rejected += !outliers.count(e);
  EXPECT_LE(inliers_rejected, inliers / 20) << "true edges rejected";
}

// The sphere's radius (10 m) is the trajectory's RMS distance from its centroid: 1% of it.
constexpr double kOnePercentOfRadius = 0.1;  // [m]

double positionRmse(const PoseEstimates<SE3>& a, const PoseEstimates<SE3>& b) {
  double sum = 0;
  for (const auto& [id, pose] : b) sum += (a.at(id).translation() - pose.translation()).squaredNorm();
  return std::sqrt(sum / static_cast<double>(b.size()));
}

}  // namespace

TEST(RobustPoseGraph, GncRejectsRandomWrongLoopsAndReachesTheCleanOptimum) {
  const SyntheticPoseGraph s = sphere();
  PoseGraphOptions options;
  const auto clean = optimizePoseGraph(s.graph, options);
  const std::size_t loops = countLoopClosures(s.graph);
  PoseGraph3D corrupted = s.graph;
  const std::set<std::size_t> outliers = corrupt(corrupted, clean.poses, 0.7, 3);
  ASSERT_EQ(countLoopClosures(corrupted), loops + outliers.size());

  const auto plain = optimizePoseGraph(corrupted, options);
  EXPECT_GT(positionRmse(plain.poses, clean.poses), 0.5) << "the wrong loops must bend the plain solution";

  const auto robust = optimizePoseGraphGnc(corrupted, options);
  EXPECT_EQ(robust.suspect.size(), loops + outliers.size());
  expectRejected(robust.rejected, outliers, loops);
  EXPECT_LT(positionRmse(robust.result.poses, clean.poses), kOnePercentOfRadius);
  EXPECT_LT(robust.result.chi2, 1.01 * clean.chi2);  // over the kept edges
  EXPECT_GT(robust.steps, 0);
}

TEST(RobustPoseGraph, GncOnAGraphWithoutOutliersKeepsItsLoopsAndItsOptimum) {
  const SyntheticPoseGraph s = sphere();
  const std::size_t loops = countLoopClosures(s.graph);
  for (Objective objective : {Objective::Chi2, Objective::SeSync}) {
    PoseGraphOptions options;
    options.objective = objective;
    const auto plain = optimizePoseGraph(s.graph, options);
    const auto robust = optimizePoseGraphGnc(s.graph, options);
    expectRejected(robust.rejected, {}, loops);
    EXPECT_LT(positionRmse(robust.result.poses, plain.poses), kOnePercentOfRadius) << toString(objective);
  }
}

TEST(RobustPoseGraph, EveryEdgeSuspectStillFindsTheWrongLoops) {
  const SyntheticPoseGraph s = sphere();
  PoseGraph3D corrupted = s.graph;
  const std::set<std::size_t> outliers = corrupt(corrupted, s.ground_truth, 0.2, 8);
  GncOptions gnc;
  gnc.all_edges_suspect = true;
  PoseGraphOptions options;
  options.objective = Objective::SeSync;
  const auto robust = optimizePoseGraphGnc(corrupted, options, gnc);
  EXPECT_EQ(robust.suspect.size(), corrupted.edges.size());
  expectRejected(robust.rejected, outliers, s.graph.edges.size());
  EXPECT_LT(positionRmse(robust.result.poses, optimizePoseGraph(s.graph, options).poses), kOnePercentOfRadius);
}

TEST(RobustPoseGraph, GncRejectsAGroupOfMutuallyConsistentWrongLoops) {
  const SyntheticPoseGraph s = sphere();
  PoseGraphOptions options;
  const auto clean = optimizePoseGraph(s.graph, options);
  PoseGraph3D corrupted = s.graph;
  const std::set<std::size_t> outliers = corrupt(corrupted, clean.poses, 0.1, 4, 6);
  const auto robust = optimizePoseGraphGnc(corrupted, options);
  expectRejected(robust.rejected, outliers, countLoopClosures(s.graph));
  EXPECT_LT(positionRmse(robust.result.poses, clean.poses), kOnePercentOfRadius);
}

TEST(RobustPoseGraph, HuberIsBentByManyWrongLoopsWhereGncIsNot) {
  const SyntheticPoseGraph s = sphere();
  PoseGraphOptions options;
  const auto clean = optimizePoseGraph(s.graph, options);
  PoseGraph3D corrupted = s.graph;
  corrupt(corrupted, clean.poses, 0.5, 6);
  for (RobustMethod m : {RobustMethod::Huber, RobustMethod::Cauchy, RobustMethod::Dcs}) {
    const auto r = optimizeRobustPoseGraph(corrupted, options, m);
    EXPECT_EQ(r.suspect.size(), countLoopClosures(corrupted)) << toString(m);
    // (Cauchy and DCS, redescending, may survive this small graph; bench/robust shows where they do not.)
    if (m == RobustMethod::Huber) {
      EXPECT_GT(positionRmse(r.result.poses, clean.poses), kOnePercentOfRadius);
    }
  }
  const auto gnc = optimizeRobustPoseGraph(corrupted, options, RobustMethod::Gnc);
  EXPECT_LT(positionRmse(gnc.result.poses, clean.poses), kOnePercentOfRadius);
}

TEST(RobustPoseGraph, OutlierGroupsAgreeWithTheOdometryAndOneAnother) {
  const SyntheticPoseGraph s = sphere();
  PoseGraph3D g = s.graph;
  const std::set<std::size_t> outliers = corrupt(g, s.ground_truth, 0.25, 2, 5);
  ASSERT_EQ(outliers.size() % 5, 0u);
  // Within a group (consecutive added edges a+i -> b+i), the cycle a+i -> b+i -> b+i+1 -> a+i+1 -> a+i closes
  // on the reference poses.
  std::vector<std::size_t> added(outliers.begin(), outliers.end());
  for (std::size_t k = 0; k + 1 < added.size(); ++k) {
    if (k % 5 == 4) continue;
    const auto &e = g.edges[added[k]], &f = g.edges[added[k + 1]];
    ASSERT_EQ(f.from, e.from + 1);
    ASSERT_EQ(f.to, e.to + 1);
    const auto& x = s.ground_truth;
    const SE3 cycle = e.measurement * x.at(e.to).between(x.at(f.to)) * f.measurement.inverse() *
                      x.at(f.from).between(x.at(e.from));
    EXPECT_LT(cycle.log().norm(), 1e-9);
    // ... and not with the map: the loop is off its reference value by more than noise.
    EXPECT_GT(x.at(e.from).between(x.at(e.to)).between(e.measurement).log().norm(), 0.05);
  }
  OutlierLoopOptions bad;
  bad.fraction = 1.0;
  EXPECT_THROW(addOutlierLoops(g, s.ground_truth, bad), InvalidArgument);
  bad = OutlierLoopOptions{};
  bad.group_size = 0;
  EXPECT_THROW(addOutlierLoops(g, s.ground_truth, bad), InvalidArgument);
}

TEST(RobustPoseGraph, LeastSquaresFirstTakesAConsistentGraphAsItIsAndStillFindsWrongLoops) {
  const SyntheticPoseGraph s = sphere();
  PoseGraphOptions options;
  GncOptions first;
  first.least_squares_first = true;
  // No wrong loop, poses from the odometry: one solve, nothing rejected, the least-squares optimum.
  const auto clean = optimizePoseGraph(s.graph, options);
  const auto kept = optimizePoseGraphGnc(s.graph, options, first);
  EXPECT_EQ(kept.steps, 0);
  EXPECT_TRUE(kept.rejected.empty());
  EXPECT_EQ(kept.suspect.size(), countLoopClosures(s.graph));
  EXPECT_LT(positionRmse(kept.result.poses, clean.poses), 1e-6);
  EXPECT_NEAR(kept.result.chi2, clean.chi2, 1e-6 * clean.chi2);
  // Wrong loops, poses at the clean optimum (as a map validated before them would have): least squares leaves some
  // loop beyond the threshold, so GNC runs and rejects them all.
  PoseGraph3D corrupted = s.graph;
  const std::set<std::size_t> outliers = corrupt(corrupted, clean.poses, 0.2, 3);
  corrupted.poses = clean.poses;
  const auto robust = optimizePoseGraphGnc(corrupted, options, first);
  EXPECT_GT(robust.steps, 0);
  expectRejected(robust.rejected, outliers, countLoopClosures(s.graph));
  EXPECT_LT(positionRmse(robust.result.poses, clean.poses), kOnePercentOfRadius);
  PoseGraph3D no_estimates = s.graph;
  no_estimates.poses.erase(no_estimates.poses.begin());
  EXPECT_THROW(optimizePoseGraphGnc(no_estimates, options, first), InvalidArgument);
}

TEST(RobustPoseGraph, DcsWeightAndLoss) {
  const RobustLoss dcs = RobustLoss::dcs(1.0);  // Phi = 1
  EXPECT_EQ(dcs.weight(0.5), 1.0);
  EXPECT_NEAR(dcs.weight(3.0), 0.25, 1e-15);  // (2 / (1 + 3))^2
  // The objective's rho is continuous at Phi and its slope is the weight.
  FactorGraph g;
  g.addPose2(X(0), Pose2());
  g.addPose2(X(1), Pose2(1, 0, 0));
  auto factor = std::make_shared<BetweenFactorSE2>(X(0), X(1), Pose2(), Matrix3::Identity());
  factor->setLoss(dcs);
  g.add(factor);
  const auto rho = [&](double x) {
    g.setPose2(X(1), Pose2(x, 0, 0));
    return g.objective();
  };
  EXPECT_NEAR(rho(1.0), 1.0, 1e-12);
  EXPECT_NEAR(rho(2.0), 3.0 - 4.0 / 5.0, 1e-12);
  const double h = 1e-6, s = 3.0;  // d rho / d(|r|^2) at |r|^2 = 3
  EXPECT_NEAR((rho(std::sqrt(s + h)) - rho(std::sqrt(s - h))) / (2 * h), dcs.weight(s), 1e-6);
}

TEST(RobustPoseGraph, TruncatedLeastSquaresWeight) {
  const double c2 = 10, mu = 1;
  EXPECT_EQ(gncTlsWeight(4.9, mu, c2), 1.0);   // below mu / (mu + 1) c2
  EXPECT_EQ(gncTlsWeight(20.1, mu, c2), 0.0);  // above (mu + 1) / mu c2
  EXPECT_NEAR(gncTlsWeight(10, mu, c2), std::sqrt(2.0) - 1, 1e-12);
  // As mu grows the weight tends to a step at c2.
  EXPECT_EQ(gncTlsWeight(9.9, 1e4, c2), 1.0);
  EXPECT_EQ(gncTlsWeight(10.1, 1e4, c2), 0.0);
}

TEST(RobustPoseGraph, BadOptionsAndNamesAreRefused) {
  EXPECT_EQ(parseRobustMethod("gnc"), RobustMethod::Gnc);
  EXPECT_EQ(parseRobustMethod("none"), RobustMethod::None);
  EXPECT_EQ(parseRobustMethod("dcs"), RobustMethod::Dcs);
  EXPECT_THROW(parseRobustMethod("GNC!"), InvalidArgument);
  const SyntheticPoseGraph s = sphere();
  GncOptions gnc;
  gnc.mu_factor = 1.0;
  EXPECT_THROW(optimizePoseGraphGnc(s.graph, PoseGraphOptions{}, gnc), InvalidArgument);
  gnc = GncOptions{};
  gnc.inlier_chi2 = -1;
  EXPECT_THROW(optimizePoseGraphGnc(s.graph, PoseGraphOptions{}, gnc), InvalidArgument);
}

}  // namespace strata
