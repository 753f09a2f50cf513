#include "strata/semantics/plane_extractor.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "strata/core/random.h"

namespace strata {
namespace {

// Points on a rectangle: origin + s * a + t * b for s, t in [0, 1], with Gaussian noise along n.
void addPatch(std::vector<Eigen::Vector3f>* points, const Vector3& origin, const Vector3& a, const Vector3& b,
              int count, double noise, Rng& rng) {
  const Vector3 n = a.cross(b).normalized();
  for (int i = 0; i < count; ++i) {
    const Vector3 p = origin + rng.uniform() * a + rng.uniform() * b + noise * rng.normal() * n;
    points->push_back(p.cast<float>());
  }
}

}  // namespace

TEST(PlaneExtractor, FindsAWallAndTheFloorFacingTheSensor) {
  Rng rng(1);
  std::vector<Eigen::Vector3f> points;
  addPatch(&points, {2, -3, -1.2}, {0, 6, 0}, {0, 0, 2.7}, 3000, 0.01, rng);  // wall x = 2
  addPatch(&points, {-3, -3, -1.2}, {5, 0, 0}, {0, 6, 0}, 3000, 0.01, rng);   // floor z = -1.2
  const auto planes = extractPlanes(points);
  ASSERT_EQ(planes.size(), 2u);
  bool wall = false, floor = false;
  for (const PlaneObservation& p : planes) {
    EXPECT_GT(p.plane.distance(), 0);  // the sensor at the origin is on the side the normal points to
    if (p.plane.normal().isApprox(Vector3(-1, 0, 0), 1e-2)) {
      wall = true;
      EXPECT_NEAR(p.plane.distance(), 2.0, 0.01);
    }
    if (p.plane.normal().isApprox(Vector3(0, 0, 1), 1e-2)) {
      floor = true;
      EXPECT_NEAR(p.plane.distance(), 1.2, 0.01);
    }
    EXPECT_GT(p.information(2, 2), 0);
    EXPECT_FALSE(p.sample.empty());
  }
  EXPECT_TRUE(wall && floor);
}

TEST(PlaneExtractor, DropsInvalidPointsAndReportsThem) {
  Rng rng(2);
  std::vector<Eigen::Vector3f> points;
  addPatch(&points, {2, -3, -1.2}, {0, 6, 0}, {0, 0, 2.7}, 2000, 0.01, rng);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  points.push_back({nan, 0, 0});
  points.push_back({0, inf, 0});
  PlaneExtractionReport report;
  const auto planes = extractPlanes(points, {}, &report);
  EXPECT_EQ(report.invalid_points, 2u);
  EXPECT_EQ(report.input_points, 2002u);
  ASSERT_EQ(planes.size(), 1u);
}

TEST(PlaneExtractor, NoPlaneInTooFewPointsOrInAStrip) {
  EXPECT_TRUE(extractPlanes({}).empty());
  EXPECT_TRUE(extractPlanes({{1, 2, 3}, {1, 2, 4}, {2, 2, 3}}).empty());
  // A 3 cm wide strip along a line: within any plane's band through it, but not a surface.
  Rng rng(3);
  std::vector<Eigen::Vector3f> strip;
  for (int i = 0; i < 2000; ++i)
    strip.push_back(Vector3(rng.uniform(-4, 4), 2 + rng.uniform(0, 0.03), -1.2).cast<float>());
  EXPECT_TRUE(extractPlanes(strip).empty());
}

}  // namespace strata
