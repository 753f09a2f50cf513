#include "strata/graph/pose_graph_initialization.h"

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {
namespace {

// A noiseless graph over random poses: a chain plus random extra edges.
template <class PoseT, class Sample>
PoseGraph<PoseT> exactGraph(const PoseEstimates<PoseT>& truth, int extra, Rng& rng) {
  PoseGraph<PoseT> g;
  const std::uint64_t n = truth.size();
  auto connect = [&](std::uint64_t i, std::uint64_t j) {
    typename PoseGraph<PoseT>::Edge e;
    e.from = i;
    e.to = j;
    e.measurement = truth.at(i).between(truth.at(j));
    g.edges.push_back(e);
  };
  for (std::uint64_t i = 0; i + 1 < n; ++i) connect(i, i + 1);
  for (int k = 0; k < extra; ++k) {
    const std::uint64_t i = rng.index(n), j = rng.index(n);
    if (i != j) connect(i, j);
  }
  return g;
}

PoseEstimates<SE3> randomPoses3(Rng& rng, int n) {
  PoseEstimates<SE3> out;
  for (int i = 0; i < n; ++i) out[i] = SE3(SO3::exp(rng.normal3(1.5)), rng.normal3(5));
  return out;
}

PoseEstimates<Pose2> randomPoses2(Rng& rng, int n) {
  PoseEstimates<Pose2> out;
  for (int i = 0; i < n; ++i) out[i] = Pose2(rng.normal(0, 5), rng.normal(0, 5), rng.uniform(-3, 3));
  return out;
}

}  // namespace

TEST(ChordalInitialization, RecoversNoiselessPoses3D) {
  Rng rng(21);
  const auto truth = randomPoses3(rng, 40);
  const auto g = exactGraph<SE3, int>(truth, 60, rng);
  const std::vector<SeSyncWeights> w(g.edges.size(), {2.0, 1.0});
  const auto est = chordalInitialization(g, w, 0, truth.at(0));
  for (const auto& [id, pose] : truth) EXPECT_TRUE(est.at(id).isApprox(pose, 1e-8)) << id;
}

TEST(ChordalInitialization, RecoversNoiselessPoses2D) {
  Rng rng(22);
  const auto truth = randomPoses2(rng, 40);
  const auto g = exactGraph<Pose2, int>(truth, 60, rng);
  const std::vector<SeSyncWeights> w(g.edges.size(), {1.0, 3.0});
  const auto est = chordalInitialization(g, w, 5, truth.at(5));
  for (const auto& [id, pose] : truth) EXPECT_TRUE(est.at(id).isApprox(pose, 1e-8)) << id;
}

TEST(OdometryInitialization, ComposesAlongTheSpanningTree) {
  Rng rng(23);
  const auto truth = randomPoses3(rng, 30);
  auto g = exactGraph<SE3, int>(truth, 10, rng);
  // Reverse one chain edge: the tree must use its inverse.
  std::swap(g.edges[3].from, g.edges[3].to);
  g.edges[3].measurement = g.edges[3].measurement.inverse();
  const auto est = odometryInitialization(g, 0, truth.at(0));
  for (const auto& [id, pose] : truth) EXPECT_TRUE(est.at(id).isApprox(pose, 1e-8)) << id;
}

TEST(Initialization, RejectsDisconnectedGraphs) {
  PoseGraph2D g;
  g.edges.push_back({0, 1, Pose2(1, 0, 0), Matrix3::Identity(), 1});
  g.edges.push_back({2, 3, Pose2(1, 0, 0), Matrix3::Identity(), 2});
  EXPECT_THROW(odometryInitialization(g, 0, Pose2()), InvalidArgument);
  EXPECT_THROW(chordalInitialization(g, std::vector<SeSyncWeights>(2, {1, 1}), 0, Pose2()), InvalidArgument);
}

}  // namespace strata
