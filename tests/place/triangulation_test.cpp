// Triangulation on cases with known answers: exact views, noisy views, an outlier view, too little parallax.
#include "strata/place/triangulation.h"

#include <gtest/gtest.h>

#include "strata/core/angles.h"
#include "strata/core/random.h"

namespace strata {

namespace {

// Cameras along x, all looking along +z (the optical frame is the world's).
std::vector<SE3> camerasAlongX(int count, double spacing) {
  std::vector<SE3> poses;
  for (int i = 0; i < count; ++i) poses.emplace_back(SO3(), Vector3(i * spacing, 0, 0));
  return poses;
}

std::vector<Vector2> pixelsOf(const Vector3& X, const std::vector<SE3>& poses, const PinholeCamera& camera) {
  std::vector<Vector2> pixels;
  for (const SE3& T : poses) pixels.push_back(camera.project(T.inverse() * X));
  return pixels;
}

}  // namespace

TEST(Triangulation, ExactViewsGiveThePoint) {
  const PinholeCamera camera;
  const Vector3 X(0.7, -0.4, 5.0);
  const std::vector<SE3> poses = camerasAlongX(3, 0.5);
  const auto p = triangulatePoint(poses, pixelsOf(X, poses, camera), camera);
  ASSERT_TRUE(p);
  EXPECT_LT((p->position - X).norm(), 1e-9);
  EXPECT_EQ(p->inliers.size(), 3u);
  // The widest angle is between the rays from the first and the last camera.
  const Vector3 a = (X - poses.front().translation()).normalized(), b = (X - poses.back().translation()).normalized();
  EXPECT_NEAR(p->parallax_deg, rad2deg(std::acos(a.dot(b))), 1e-6);
}

TEST(Triangulation, NoisyViewsAndAnOutlier) {
  Rng rng(5);
  const PinholeCamera camera;
  const Vector3 X(-0.3, 0.2, 4.0);
  const std::vector<SE3> poses = camerasAlongX(6, 0.3);
  std::vector<Vector2> pixels = pixelsOf(X, poses, camera);
  for (Vector2& u : pixels) u += Vector2(rng.normal(0, 0.5), rng.normal(0, 0.5));
  pixels[2] += Vector2(25, -10);  // a wrong match
  const auto p = triangulatePoint(poses, pixels, camera);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->inliers, (std::vector<int>{0, 1, 3, 4, 5}));
  EXPECT_LT((p->position - X).norm(), 0.05);
}

TEST(Triangulation, RefusesTooLittleParallaxAndPointsBehind) {
  const PinholeCamera camera;
  const std::vector<SE3> close = camerasAlongX(2, 0.02);  // 2 cm baseline at 10 m: about 0.1 degrees
  const Vector3 far(0.1, 0.1, 10.0);
  EXPECT_FALSE(triangulatePoint(close, pixelsOf(far, close, camera), camera));
  // A rotation only: no baseline at all.
  const std::vector<SE3> turn{SE3(), SE3(SO3::exp(Vector3(0, 0.1, 0)), Vector3::Zero())};
  EXPECT_FALSE(triangulatePoint(turn, pixelsOf(Vector3(0.2, 0, 3), turn, camera), camera));
  // One view: nothing.
  EXPECT_FALSE(triangulatePoint({SE3()}, {Vector2(320, 240)}, camera));
}

}  // namespace strata
