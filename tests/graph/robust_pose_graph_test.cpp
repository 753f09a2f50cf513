// GNC over the loop closures: on graphs with known wrong loops (random pairs with random relative poses) it rejects
// every one of them, keeps 95% of the true loops or more (a true loop whose chi2 lies near the 99% quantile may go
// too: truncated least squares cannot tell it from an outlier), and lands within 1% of the trajectory's radius of
// the outlier-free optimum, where plain least squares is pulled far off; the truncated least-squares weight at its
// known values; bad options are refused.
#include "strata/graph/robust_pose_graph.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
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

// Adds `count` wrong loops between random pairs of poses at least 3 apart, each a random relative pose (up to 10 m
// and any rotation) with the information of the graph's first loop; their indices.
std::set<std::size_t> addOutlierLoops(PoseGraph3D& g, int count, std::uint64_t seed) {
  Rng rng(seed);
  const std::vector<std::uint64_t> ids = g.poseIds();
  Matrix6 information = g.edges.front().information;
  for (const auto& e : g.edges) {
    if (e.to != e.from + 1) information = e.information;
  }
  std::set<std::size_t> added;
  while (static_cast<int>(added.size()) < count) {
    const std::uint64_t a = ids[rng.index(ids.size())], b = ids[rng.index(ids.size())];
    if (a + 3 > b) continue;
    const Vector3 axis = Vector3(rng.normal(), rng.normal(), rng.normal()).normalized();
    const SE3 wrong(SO3::exp(rng.uniform(0.5, 3.0) * axis),
                    Vector3(rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-10, 10)));
    added.insert(g.edges.size());
    g.edges.push_back({a, b, wrong, information, 0});
  }
  return added;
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
  std::size_t loops = 0;
  for (const auto& e : s.graph.edges) loops += e.to != e.from + 1;
  PoseGraph3D corrupted = s.graph;
  const std::set<std::size_t> outliers = addOutlierLoops(corrupted, static_cast<int>(loops), 3);  // 50% of loops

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
  std::size_t loops = 0;
  for (const auto& e : s.graph.edges) loops += e.to != e.from + 1;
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
  const std::set<std::size_t> outliers = addOutlierLoops(corrupted, 10, 8);
  GncOptions gnc;
  gnc.all_edges_suspect = true;
  PoseGraphOptions options;
  options.objective = Objective::SeSync;
  const auto robust = optimizePoseGraphGnc(corrupted, options, gnc);
  EXPECT_EQ(robust.suspect.size(), corrupted.edges.size());
  expectRejected(robust.rejected, outliers, s.graph.edges.size());
  EXPECT_LT(positionRmse(robust.result.poses, optimizePoseGraph(s.graph, options).poses), kOnePercentOfRadius);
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
