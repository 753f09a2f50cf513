// The loop closer's bundle adjustment on a synthetic case with a known answer: three keyframes along a wall of
// points, a query displaced from them; the refined relative pose and its covariance against Ceres' own.
#include "loop_refinement.h"

#include <gtest/gtest.h>

#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/reprojection_factor.h"

namespace strata::detail {

TEST(LoopRefinement, RecoversTheQueryAndItsCovariance) {
  Rng rng(3);
  LoopProblem p;
  p.camera = PinholeCamera{};
  p.pixel_sigma = 0.5;
  for (int i = 0; i < 3; ++i) p.neighbourhood.emplace_back(SO3::exp(Vector3(0, 0.02 * i, 0)), Vector3(0.6 * i, 0, 0));
  p.anchor = 1;
  const SE3 query_truth(SO3::exp(Vector3(0.01, -0.1, 0.02)), Vector3(0.3, 0.1, 0.5));
  for (int l = 0; l < 80; ++l) {
    const Vector3 X(rng.uniform(-3, 4), rng.uniform(-2, 2), rng.uniform(4, 8));
    LocalLandmark landmark;
    landmark.position = X + rng.normal3(0.02);  // as triangulated, a little off
    for (int v = 0; v < 3; ++v) {
      const Vector3 c = p.neighbourhood[v].inverse() * X;
      landmark.views.emplace_back(v, p.camera.project(c) + Vector2(rng.normal(0, 0.5), rng.normal(0, 0.5)));
    }
    p.landmarks.push_back(landmark);
    const Vector3 q = query_truth.inverse() * X;
    p.query_views.emplace_back(l, p.camera.project(q) + Vector2(rng.normal(0, 0.5), rng.normal(0, 0.5)));
  }
  p.query = query_truth * SE3(SO3::exp(Vector3(0.01, 0, -0.01)), Vector3(0.05, -0.03, 0.02));  // PnP's start
  const auto refined = refineLoop(p);
  ASSERT_TRUE(refined);
  const SE3 truth = p.neighbourhood[p.anchor].between(query_truth);
  const SE3 error = truth.inverse() * refined->T_anchor_query;
  EXPECT_LT(error.translation().norm(), 0.01);
  EXPECT_LT(error.rotation().log().norm(), 0.002);
  EXPECT_LT(refined->rms_reprojection, 1.0);

  // The same problem built here and handed to Ceres' covariance at the refined values gives the same marginal.
  FactorGraph graph;
  for (int i = 0; i < 3; ++i) graph.addPose3(X(i), p.neighbourhood[i]);
  graph.setConstant(X(p.anchor));
  graph.addPose3(X(3), p.neighbourhood[p.anchor] * refined->T_anchor_query);
  Matrix6 prior = Matrix6::Zero();
  prior.diagonal() << Vector3::Constant(1 / (p.neighbour_translation_sigma * p.neighbour_translation_sigma)),
      Vector3::Constant(4 / (p.neighbour_rotation_sigma * p.neighbour_rotation_sigma));
  for (int i = 0; i < 2; ++i) graph.emplace<BetweenFactorSE3>(X(i), X(i + 1), p.neighbourhood[i].between(p.neighbourhood[i + 1]), prior);
  for (std::size_t l = 0; l < p.landmarks.size(); ++l) {
    graph.addPoint3(L(l), p.landmarks[l].position);
    for (const auto& [v, pixel] : p.landmarks[l].views) {
      graph.emplace<ReprojectionFactor>(X(v), L(l), pixel, p.camera, p.T_body_camera, p.pixel_sigma);
    }
  }
  for (const auto& [l, pixel] : p.query_views) graph.emplace<ReprojectionFactor>(X(3), L(l), pixel, p.camera, p.T_body_camera, p.pixel_sigma);
  Optimizer optimizer(graph);
  optimizer.optimize();
  const auto ceres = optimizer.marginalCovariance(X(3));
  ASSERT_TRUE(ceres);
  EXPECT_LT((*ceres - MatrixX(refined->covariance)).norm(), 1e-2 * ceres->norm());  // 0.1% here
}

}  // namespace strata::detail
