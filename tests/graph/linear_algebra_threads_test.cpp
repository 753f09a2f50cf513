#include "strata/graph/linear_algebra_threads.h"

#include <gtest/gtest.h>

#include "strata/graph/pose_graph_optimizer.h"
#include "strata/graph/synthetic_pose_graph.h"

namespace strata {
namespace {

// The test binary links CHOLMOD (through Ceres and strata_graph), which brings a BLAS and an OpenMP runtime.
TEST(LinearAlgebraThreads, TheLoadedLibrariesTakeTheSettingAndSolvesStillWork) {
  EXPECT_TRUE(setLinearAlgebraThreads(2));
  EXPECT_TRUE(setLinearAlgebraThreads(0));  // clamped to one thread
  EXPECT_TRUE(setLinearAlgebraThreads(1));
  SphereOptions sphere;
  sphere.rings = 6;
  sphere.poses_per_ring = 8;
  const auto r = optimizePoseGraph(makeSpherePoseGraph(sphere).graph, PoseGraphOptions{});
  EXPECT_TRUE(r.summary.converged);
  EXPECT_LT(r.summary.final_cost, r.summary.initial_cost);
}

}  // namespace
}  // namespace strata
