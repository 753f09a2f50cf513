// Metric verification on a synthetic scene with a known answer: points seen by a candidate camera, its successor and
// a query camera, each point with its own distinctive descriptor.
#include "strata/place/metric_verification.h"

#include <gtest/gtest.h>

#include "strata/core/random.h"

namespace strata {
namespace {

ImageFeatures view(const std::vector<Vector3>& world, const Descriptors& descriptors, const SE3& T_world_camera,
                   const PinholeCamera& c, Rng& rng, double pixel_noise) {
  ImageFeatures f;
  f.width = 640;
  f.height = 480;
  std::vector<int> seen;
  const SE3 T_camera_world = T_world_camera.inverse();
  for (std::size_t i = 0; i < world.size(); ++i) {
    const Vector3 p = T_camera_world * world[i];
    if (p.z() < 0.5) continue;
    const Vector2 u(c.fx * p.x() / p.z() + c.cx + rng.normal(0, pixel_noise),
                    c.fy * p.y() / p.z() + c.cy + rng.normal(0, pixel_noise));
    if (u.x() < 0 || u.x() >= 640 || u.y() < 0 || u.y() >= 480) continue;
    f.keypoints.push_back(u);
    seen.push_back(static_cast<int>(i));
  }
  f.descriptors.resize(static_cast<Eigen::Index>(seen.size()), descriptors.cols());
  for (std::size_t k = 0; k < seen.size(); ++k)
    f.descriptors.row(static_cast<Eigen::Index>(k)) = descriptors.row(seen[k]);
  return f;
}

}  // namespace

TEST(MetricVerification, RecoversTheQueryPoseWithScale) {
  Rng rng(31);
  std::vector<Vector3> world;
  for (int i = 0; i < 300; ++i) world.emplace_back(rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(4, 9));
  Descriptors descriptors(300, 32);
  for (int i = 0; i < 300; ++i) {
    for (int j = 0; j < 32; ++j) descriptors(i, j) = static_cast<float>(rng.normal(0, 10));
  }
  const PinholeCamera camera;
  const SE3 candidate;  // at the origin, looking along z
  const SE3 next(SO3::exp(Vector3(0, 0.02, 0)), Vector3(0.4, 0, 0));
  const SE3 query(SO3::exp(Vector3(0.01, -0.05, 0.02)), Vector3(-0.6, 0.1, 0.3));
  const auto result = verifyMetric(view(world, descriptors, candidate, camera, rng, 0.3),
                                   view(world, descriptors, next, camera, rng, 0.3), next,
                                   view(world, descriptors, query, camera, rng, 0.3), camera);
  ASSERT_TRUE(result);
  EXPECT_GT(result->inliers, 200);
  const SE3 error = query.inverse() * result->T_candidate_query;
  EXPECT_LT(error.translation().norm(), 0.03);
  EXPECT_LT(error.rotation().log().norm(), 0.005);
}

TEST(MetricVerification, RefusesUnrelatedViews) {
  Rng rng(32);
  std::vector<Vector3> a, b;
  for (int i = 0; i < 200; ++i) a.emplace_back(rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(4, 9));
  for (int i = 0; i < 200; ++i) b.emplace_back(rng.uniform(-3, 3), rng.uniform(-2, 2), rng.uniform(4, 9));
  Descriptors da(200, 32), db(200, 32);
  for (int i = 0; i < 200; ++i) {
    for (int j = 0; j < 32; ++j) {
      da(i, j) = static_cast<float>(rng.normal(0, 10));
      db(i, j) = static_cast<float>(rng.normal(0, 10));
    }
  }
  const PinholeCamera camera;
  const SE3 next(SO3(), Vector3(0.4, 0, 0));
  EXPECT_FALSE(verifyMetric(view(a, da, SE3(), camera, rng, 0.3), view(a, da, next, camera, rng, 0.3), next,
                            view(b, db, SE3(), camera, rng, 0.3), camera));
}

}  // namespace strata

namespace strata {

// Three points and four features with a known answer: the point already matched stays out, an ambiguous pair of
// look-alike descriptors is settled by position, a feature too far from any projection and a descriptor too far
// from its point find nothing.
TEST(MatchByProjection, MatchesByPositionAndDescriptor) {
  const PinholeCamera camera{500, 500, 320, 240};
  const SE3 T_candidate_query(SO3(), Vector3(0.2, 0, 0));
  // Points in the candidate frame; in the query (x - 0.2) they project to (320 + 500 (x - 0.2) / z, 240 + 500 y / z).
  const std::vector<Vector3> points{{0.2, 0, 5}, {1.2, 0, 5}, {0.2, 1, 5}, {-0.8, 0, 5}};
  Descriptors point_descriptors(4, 2);
  point_descriptors << 0, 0, 10, 10, 10, 10.5f, 50, 50;  // points 1 and 2 look alike
  ImageFeatures query;
  query.keypoints = {{320, 240}, {421, 241}, {319, 339}, {220, 240}, {600, 400}};
  query.descriptors.resize(5, 2);
  query.descriptors << 0, 0, 10.2f, 10.2f, 10.3f, 10.4f, 90, 90, 10, 10;
  const std::vector<std::pair<int, int>> matched{{0, 0}};
  const auto found = matchByProjection(points, point_descriptors, query, camera, T_candidate_query, matched, 4.0, 4.0f);
  EXPECT_EQ(found, (std::vector<std::pair<int, int>>{{1, 1}, {2, 2}}));  // point 3's feature is 40 apart: no match
  // A query camera placed 1 m to the side projects everything elsewhere: nothing within the radius.
  EXPECT_TRUE(
      matchByProjection(points, point_descriptors, query, camera, SE3(SO3(), Vector3(1.2, 0, 0)), matched, 4.0, 4.0f)
          .empty());
}

}  // namespace strata
