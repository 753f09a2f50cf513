// The odometry-chain reduction: composed runs with known answers (pure translations add their covariances; a
// Monte Carlo composition of noisy edges matches the propagated covariance), the poses it keeps, the optimum it
// shares with the full graph at those poses, the same GNC verdicts on a graph with wrong loops, malformed chains
// refused.
#include "strata/graph/pose_graph_reduction.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/outlier_loops.h"
#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/robust_pose_graph.h"
#include "strata/graph/synthetic_pose_graph.h"

namespace strata {
namespace {

Matrix6 diagonalInformation(double translation_sigma, double rotation_sigma) {
  Vector6 d;
  d << Vector3::Constant(1 / (translation_sigma * translation_sigma)),
      Vector3::Constant(4 / (rotation_sigma * rotation_sigma));  // PoseGraph's vec(q) ~ phi / 2
  return d.asDiagonal();
}

PoseGraph3D::Edge edge(std::uint64_t from, std::uint64_t to, const SE3& measurement, const Matrix6& information) {
  return {from, to, measurement, information, 0};
}

// The sphere with only every `stride`-th of its loop closures: long odometry runs between the loops' poses.
PoseGraph3D sparseSphere(int stride) {
  SphereOptions o;
  o.rings = 6;
  o.poses_per_ring = 24;
  o.radius = 10;
  o.seed = 11;
  PoseGraph3D g = makeSpherePoseGraph(o).graph;
  PoseGraph3D sparse = g;
  sparse.edges.clear();
  int loop = 0;
  for (const auto& e : g.edges) {
    if (!PoseGraph3D::isLoopClosure(e) || loop++ % stride == 0) sparse.edges.push_back(e);
  }
  return sparse;
}

TEST(PoseGraphReduction, PureTranslationsAddTheirCovariances) {
  std::vector<PoseGraph3D::Edge> chain;
  for (std::uint64_t k = 0; k < 4; ++k) {
    chain.push_back(edge(k, k + 1, SE3(SO3(), Vector3(1, 0, 0)), diagonalInformation(0.1, 1e-6)));
  }
  const ComposedOdometry run = composeOdometry(chain, 1, 4);
  EXPECT_LT((run.measurement.translation() - Vector3(3, 0, 0)).norm(), 1e-12);
  EXPECT_LT((run.measurement.rotation().matrix() - Matrix3::Identity()).norm(), 1e-12);
  // Rotations this small move nothing: the translation block is 3 x 0.01, the rest next to nothing.
  EXPECT_NEAR(run.covariance(0, 0), 0.03, 1e-9);
  EXPECT_NEAR(run.covariance(1, 1), 0.03, 1e-9);
  EXPECT_NEAR(run.covariance(2, 2), 0.03, 1e-9);
  EXPECT_LT((run.covariance.bottomRightCorner<3, 3>()).norm(), 1e-11);
}

TEST(PoseGraphReduction, ComposedCovarianceMatchesMonteCarlo) {
  // A turning run: rotation noise at one pose moves the later translations (the adjoint's coupling).
  std::vector<PoseGraph3D::Edge> chain;
  const double ts = 0.01, rs = 0.01;
  for (std::uint64_t k = 0; k < 6; ++k) {
    Vector6 xi;
    xi << 1.0, 0.2, 0.0, 0.0, 0.1, 0.4;
    chain.push_back(edge(k, k + 1, SE3::exp(xi), diagonalInformation(ts, rs)));
  }
  const ComposedOdometry run = composeOdometry(chain, 0, 6);
  Rng rng(7);
  Matrix6 sample_covariance = Matrix6::Zero();
  const int samples = 20000;
  for (int s = 0; s < samples; ++s) {
    SE3 T;
    for (const auto& e : chain) {
      Vector6 noise;
      noise << rng.normal3(ts), rng.normal3(rs);
      T = T * e.measurement * SE3::exp(noise);
    }
    const Vector6 d = run.measurement.between(T).log();
    sample_covariance += d * d.transpose() / samples;
  }
  // Sampling error on 20,000 draws is about 1% of each variance; first-order propagation adds less at these sigmas.
  EXPECT_LT((sample_covariance - run.covariance).norm(), 0.05 * run.covariance.norm());
}

TEST(PoseGraphReduction, KeepsTheLoopsPosesAndAPoseBetweenAdjacentEnds) {
  PoseGraph3D g;
  for (std::uint64_t k = 0; k < 40; ++k) g.edges.push_back(edge(k, k + 1, SE3(), Matrix6::Identity()));
  for (std::uint64_t k = 0; k <= 40; ++k) g.poses[k] = SE3();
  g.edges.push_back(edge(30, 10, SE3(), Matrix6::Identity()));  // nothing kept between 10 and 30: 20 joins them
  g.edges.push_back(edge(35, 33, SE3(), Matrix6::Identity()));  // 34 joins them
  g.fixed.insert(5);
  const ReducedPoseGraph r = reduceOdometryChains(g);
  EXPECT_EQ(r.original_id, (std::vector<std::uint64_t>{0, 5, 10, 20, 30, 33, 34, 35, 40}));
  ASSERT_EQ(r.graph.edges.size(), 8u + 2u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(r.graph.edges[i].from, i);
    EXPECT_EQ(r.graph.edges[i].to, i + 1);
  }
  EXPECT_EQ(r.graph.edges[8].from, 4u);
  EXPECT_EQ(r.graph.edges[8].to, 2u);
  EXPECT_EQ(r.graph.edges[9].from, 7u);
  EXPECT_EQ(r.graph.edges[9].to, 5u);
  EXPECT_EQ(r.original_edge, (std::vector<std::size_t>{40, 41}));
  EXPECT_EQ(r.graph.fixed, (std::set<std::uint64_t>{1}));
  EXPECT_EQ(r.graph.poses.size(), 9u);
  EXPECT_TRUE(PoseGraph3D::isLoopClosure(r.graph.edges[8]));
  EXPECT_TRUE(PoseGraph3D::isLoopClosure(r.graph.edges[9]));
}

TEST(PoseGraphReduction, SharesTheFullGraphsOptimumAtTheKeptPoses) {
  const PoseGraph3D g = sparseSphere(8);
  const ReducedPoseGraph r = reduceOdometryChains(g);
  ASSERT_LT(r.graph.poses.size(), g.poses.size() / 2);
  PoseGraphOptions options;
  const auto full = optimizePoseGraph(g, options);
  const auto reduced = optimizePoseGraph(r.graph, options);
  double worst = 0;
  for (std::size_t i = 0; i < r.original_id.size(); ++i) {
    const SE3 a = full.poses.at(r.original_id[i]), b = reduced.poses.at(i);
    worst = std::max(worst, (a.translation() - b.translation()).norm());
  }
  // 5 cm odometry noise over runs of up to 24 poses; the linearized covariance moves the optimum by millimetres.
  EXPECT_LT(worst, 0.01);
}

TEST(PoseGraphReduction, GncDecidesTheSameLoops) {
  PoseGraph3D g = sparseSphere(3);
  OutlierLoopOptions o;
  o.fraction = 0.3;
  o.seed = 4;
  PoseGraphOptions options;
  const auto clean = optimizePoseGraph(g, options);
  const CorruptedPoseGraph<SE3> c = addOutlierLoops(g, clean.poses, o);
  const ReducedPoseGraph r = reduceOdometryChains(c.graph);
  const auto full = optimizePoseGraphGnc(c.graph, options);
  const auto reduced = optimizePoseGraphGnc(r.graph, options);
  std::set<std::size_t> reduced_rejected;
  const std::size_t runs = r.original_id.size() - 1;
  for (std::size_t e : reduced.rejected) reduced_rejected.insert(r.original_edge.at(e - runs));
  EXPECT_EQ(reduced_rejected, std::set<std::size_t>(full.rejected.begin(), full.rejected.end()));
  for (std::size_t e : c.outliers) EXPECT_TRUE(reduced_rejected.count(e)) << "wrong loop " << e << " kept";
}

TEST(PoseGraphReduction, RefusesWhatIsNotAnOdometryChain) {
  PoseGraph3D g;
  g.edges.push_back(edge(0, 1, SE3(), Matrix6::Identity()));
  g.edges.push_back(edge(2, 3, SE3(), Matrix6::Identity()));
  EXPECT_THROW(reduceOdometryChains(g), InvalidArgument);  // no edge 1 -> 2
  g.edges.push_back(edge(1, 2, SE3(), Matrix6::Identity()));
  EXPECT_NO_THROW(reduceOdometryChains(g));
  g.edges.push_back(edge(1, 2, SE3(), Matrix6::Identity()));
  EXPECT_THROW(reduceOdometryChains(g), InvalidArgument);  // two from 1
  PoseGraph3D gap;
  gap.edges.push_back(edge(0, 1, SE3(), Matrix6::Identity()));
  gap.edges.push_back(edge(3, 1, SE3(), Matrix6::Identity()));
  EXPECT_THROW(reduceOdometryChains(gap), InvalidArgument);  // ids 0, 1, 3
  const std::vector<PoseGraph3D::Edge> chain = g.edges;
  EXPECT_THROW(composeOdometry(chain, 2, 2), InvalidArgument);
  EXPECT_THROW(composeOdometry(chain, 0, 5), InvalidArgument);
  EXPECT_TRUE(reduceOdometryChains(PoseGraph3D{}).graph.edges.empty());
}

}  // namespace
}  // namespace strata
