// SE-Sync's certificate: the optimum of the sesync objective is certified (a noisy sphere, and a ring from the
// chordal initialization), a ring wound twice around (a true local minimum that Levenberg-Marquardt stops in) is
// not, with a clearly negative eigenvalue; a pose without an estimate is an error.
#include "strata/graph/certificate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/synthetic_pose_graph.h"

namespace strata {
namespace {

// n poses on a circle of radius 5, heading along it, with exact odometry (the last edge closes the loop); the
// vertex estimates wind `turns` times around.
PoseGraph2D ring(int n, int turns) {
  PoseGraph2D g;
  const double step = 2 * M_PI / n, chord = 2 * 5.0 * std::sin(step / 2);
  Matrix3 information = Matrix3::Identity() * 100;
  information(2, 2) = 400;
  for (int i = 0; i < n; ++i) {
    const double th = turns * step * i;
    g.poses[i] = Pose2(5 * std::cos(th), 5 * std::sin(th), th + M_PI / 2);
    const Pose2 z(chord * std::cos(step / 2), chord * std::sin(step / 2), step);
    g.edges.push_back({static_cast<std::uint64_t>(i), static_cast<std::uint64_t>((i + 1) % n), z, information, 0});
  }
  return g;
}

PoseGraphOptions seSync(Initialization init) {
  PoseGraphOptions o;
  o.objective = Objective::SeSync;
  o.initialization = init;
  return o;
}

}  // namespace

TEST(Certificate, TheOptimumOfANoisySphereIsCertified) {
  SphereOptions s;
  s.rings = 8;
  s.poses_per_ring = 12;
  s.seed = 3;
  const SyntheticPoseGraph sphere = makeSpherePoseGraph(s);
  const auto r = optimizePoseGraph(sphere.graph, seSync(Initialization::Chordal));
  const Certificate c = certifySeSync(sphere.graph, r.poses);
  EXPECT_TRUE(c.certified);
  EXPECT_TRUE(c.converged);
  // Off the gauge's null directions the smallest eigenvalue is the margin: positive, and well above the tolerance.
  EXPECT_GT(c.min_eigenvalue, 1e-6 * c.max_eigenvalue);
  EXPECT_LT(c.min_eigenvalue, c.max_eigenvalue);

  CertificateOptions test_only;
  test_only.eigenvalue = false;
  const Certificate quick = certifySeSync(sphere.graph, r.poses, test_only);
  EXPECT_TRUE(quick.certified);
  EXPECT_FALSE(quick.converged);
  EXPECT_EQ(quick.eigenvalue_seconds, 0.0);
}

TEST(Certificate, ARingWoundTwiceIsALocalMinimumAndNotCertified) {
  const PoseGraph2D g = ring(24, 2);
  const auto wound = optimizePoseGraph(g, seSync(Initialization::File));
  ASSERT_TRUE(wound.summary.converged);
  const auto best = optimizePoseGraph(g, seSync(Initialization::Chordal));
  ASSERT_GT(wound.sesync_cost, 100 * best.sesync_cost + 1.0);  // a minimum, and not the global one

  const Certificate bad = certifySeSync(g, wound.poses);
  EXPECT_FALSE(bad.certified);
  EXPECT_TRUE(bad.converged);
  EXPECT_LT(bad.min_eigenvalue, -1e-3 * bad.max_eigenvalue);
  const Certificate good = certifySeSync(g, best.poses);
  EXPECT_TRUE(good.certified);
  EXPECT_GT(good.min_eigenvalue, 0.0);
}

TEST(Certificate, APoseWithoutAnEstimateIsAnError) {
  const PoseGraph2D g = ring(6, 1);
  PoseEstimates<Pose2> poses(g.poses.begin(), g.poses.end());
  poses.erase(3);
  EXPECT_THROW(certifySeSync(g, poses), InvalidArgument);
}

}  // namespace strata
