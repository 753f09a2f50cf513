// The loop closer's bundle adjustment on a synthetic case with a known answer: three keyframes along a wall of
// points, a query displaced from them; the refined relative pose and its covariance against Ceres' own. Then a
// narrow view of few points, which planes both keyframes measured pin down; and a person who moved a little
// between the visits, whose points the semantic weights leave out.
#include "loop_refinement.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/factor_graph.h"
#include "strata/graph/optimizer.h"
#include "strata/graph/reprojection_factor.h"

namespace strata::detail {

namespace {

// Three keyframes `spacing` apart along x (the middle one the anchor) and a query at query_truth, all seeing the
// points `where` draws (pixel noise 0.5 px; the points as triangulated 2 cm off); PnP's start a little off.
LoopProblem threeKeyframes(Rng& rng, double spacing, const SE3& query_truth, int points,
                           const std::function<Vector3(Rng&)>& where) {
  LoopProblem p;
  p.camera = PinholeCamera{};
  p.pixel_sigma = 0.5;
  for (int i = 0; i < 3; ++i)
    p.neighbourhood.emplace_back(SO3::exp(Vector3(0, 0.02 * i, 0)), Vector3(spacing * i, 0, 0));
  p.anchor = 1;
  const auto pixel = [&](const SE3& pose, const Vector3& X) -> Vector2 {  // not an Eigen expression of temporaries
    return p.camera.project(pose.inverse() * X) + Vector2(rng.normal(0, 0.5), rng.normal(0, 0.5));
  };
  for (int l = 0; l < points; ++l) {
    const Vector3 X = where(rng);
    LocalLandmark landmark;
    landmark.position = X + rng.normal3(0.02);
    for (int v = 0; v < 3; ++v) landmark.views.emplace_back(v, pixel(p.neighbourhood[v], X));
    p.landmarks.push_back(landmark);
    p.query_views.emplace_back(l, pixel(query_truth, X));
  }
  p.query = query_truth * SE3(SO3::exp(Vector3(0.01, 0, -0.01)), Vector3(0.05, -0.03, 0.02));
  return p;
}

// The plane n . x + d = 0 of the world as the body at T_world_body measures it, a little off.
PlaneMeasurement measure(const Plane3& world, const SE3& T_world_body, Rng& rng, double sigma) {
  PlaneMeasurement m;
  m.plane = world.transformedBy(T_world_body.inverse()).retract(rng.normal3(sigma));
  m.information = Matrix3::Identity() / (sigma * sigma);
  return m;
}

}  // namespace

TEST(LoopRefinement, RecoversTheQueryAndItsCovariance) {
  Rng rng(3);
  const SE3 query_truth(SO3::exp(Vector3(0.01, -0.1, 0.02)), Vector3(0.3, 0.1, 0.5));
  LoopProblem p = threeKeyframes(rng, 0.6, query_truth, 80,
                                 [](Rng& r) { return Vector3(r.uniform(-3, 4), r.uniform(-2, 2), r.uniform(4, 8)); });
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
  for (int i = 0; i < 2; ++i)
    graph.emplace<BetweenFactorSE3>(X(i), X(i + 1), p.neighbourhood[i].between(p.neighbourhood[i + 1]), prior);
  for (std::size_t l = 0; l < p.landmarks.size(); ++l) {
    graph.addPoint3(L(l), p.landmarks[l].position);
    for (const auto& [v, pixel] : p.landmarks[l].views) {
      graph.emplace<ReprojectionFactor>(X(v), L(l), pixel, p.camera, p.T_body_camera, p.pixel_sigma);
    }
  }
  for (const auto& [l, pixel] : p.query_views)
    graph.emplace<ReprojectionFactor>(X(3), L(l), pixel, p.camera, p.T_body_camera, p.pixel_sigma);
  Optimizer optimizer(graph);
  optimizer.optimize();
  const auto ceres = optimizer.marginalCovariance(X(3));
  ASSERT_TRUE(ceres);
  EXPECT_LT((*ceres - MatrixX(refined->covariance)).norm(), 1e-2 * ceres->norm());  // 0.1% here
}

TEST(LoopRefinement, AWeightedDownPersonDoesNotDragTheQuery) {
  Rng rng(7);
  const SE3 query_truth(SO3::exp(Vector3(0.01, -0.1, 0.02)), Vector3(0.3, 0.1, 0.5));
  LoopProblem p = threeKeyframes(rng, 0.6, query_truth, 80,
                                 [](Rng& r) { return Vector3(r.uniform(-3, 4), r.uniform(-2, 2), r.uniform(4, 8)); });
  // A person of 40 points, who stood still for the neighbourhood and stepped 1.5 cm aside before the query:
  // under 2 px, within every gate.
  const Vector3 step(0.015, 0, 0);
  for (int i = 0; i < 40; ++i) {
    const Vector3 X(rng.uniform(-0.3, 0.3), rng.uniform(-0.9, 0.9), rng.uniform(3.9, 4.1));
    LocalLandmark person;
    person.position = X;
    for (int v = 0; v < 3; ++v) person.views.emplace_back(v, p.camera.project(p.neighbourhood[v].inverse() * X));
    p.query_views.emplace_back(static_cast<int>(p.landmarks.size()),
                               p.camera.project(query_truth.inverse() * (X + step)));
    p.landmarks.push_back(person);
  }
  const SE3 truth = p.neighbourhood[p.anchor].between(query_truth);
  const auto error = [&](const LoopProblem& problem) {
    const auto refined = refineLoop(problem);
    EXPECT_TRUE(refined);
    return refined ? (truth.inverse() * refined->T_anchor_query).translation().norm() : 1e9;
  };
  const double unweighted = error(p);
  for (std::size_t l = 80; l < p.landmarks.size(); ++l) p.landmarks[l].weight = 0.01;
  const double weighted = error(p);
  LoopProblem no_person = p;
  no_person.landmarks.resize(80);
  no_person.query_views.resize(80);
  const double alone = error(no_person);
  EXPECT_GT(unweighted, 0.015);  // 24 mm here
  EXPECT_LT(weighted, 0.5 * unweighted);
  EXPECT_LT(std::abs(weighted - alone), 0.002);  // as if the person were not there: 5.8 and 6.6 mm
}

TEST(LoopRefinement, SharedPlanesPinDownANarrowView) {
  Rng rng(5);
  const SE3 query_truth(SO3::exp(Vector3(0.01, -0.05, 0.02)), Vector3(0.5, 0.1, 0.4));
  // A small patch far away: sideways motion and yaw look alike.
  LoopProblem p = threeKeyframes(rng, 0.4, query_truth, 20, [](Rng& r) {
    return Vector3(r.uniform(0, 0.6), r.uniform(-0.3, 0.3), r.uniform(7, 7.5));
  });
  const SE3 truth = p.neighbourhood[p.anchor].between(query_truth);
  const auto visual = refineLoop(p);
  ASSERT_TRUE(visual);
  EXPECT_EQ(visual->shared_planes, 0);

  // Walls on four sides, measured from both; the anchor also sees a panel 8 cm in front of one of them, which
  // leaves that wall ambiguous: it is not used.
  const std::vector<Plane3> walls = {Plane3(Vector3(1, 0, 0), 3), Plane3(Vector3(-1, 0, 0), 4),
                                     Plane3(Vector3(0, 1, 0), 2), Plane3(Vector3(0, -1, 0), 2.5),
                                     Plane3(Vector3(0, 0, -1), 10)};
  for (const Plane3& wall : walls) {
    p.anchor_planes.push_back(measure(wall, p.neighbourhood[p.anchor], rng, 0.003));
    p.query_planes.push_back(measure(wall, query_truth, rng, 0.003));
  }
  p.anchor_planes.push_back(measure(Plane3(Vector3(0, -1, 0), 2.42), p.neighbourhood[p.anchor], rng, 0.003));
  const auto joint = refineLoop(p);
  ASSERT_TRUE(joint);
  EXPECT_EQ(joint->shared_planes, 4);
  const SE3 error = truth.inverse() * joint->T_anchor_query;
  const SE3 visual_error = truth.inverse() * visual->T_anchor_query;
  EXPECT_GT(visual_error.translation().norm(), 0.05);  // 15 cm, 1.2 degrees here
  EXPECT_LT(error.translation().norm(), 0.01);         // 5 mm, 0.3 degrees
  EXPECT_LT(error.rotation().log().norm(), 0.25 * visual_error.rotation().log().norm());
  // Much better known than from the camera alone.
  const auto traces = [](const Matrix6& c) {
    return Vector2(c.topLeftCorner<3, 3>().trace(), c.bottomRightCorner<3, 3>().trace());
  };
  EXPECT_LT(traces(joint->covariance).x(), 0.1 * traces(visual->covariance).x());
  EXPECT_LT(traces(joint->covariance).y(), 0.1 * traces(visual->covariance).y());

  // A plane measured wrongly on the query side (as if it were another wall) is found out and dropped.
  p.query_planes[0].plane = p.query_planes[0].plane.retract(Vector3(0, 0, 0.15));
  const auto with_outlier = refineLoop(p);
  ASSERT_TRUE(with_outlier);
  EXPECT_EQ(with_outlier->shared_planes, 3);
  EXPECT_LT((truth.inverse() * with_outlier->T_anchor_query).translation().norm(), 0.01);
}

}  // namespace strata::detail
