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

// A 16-beam lidar's scan (2 degrees between beams and along each ring, 1 cm noise along the ray) from the origin,
// inside a convex room bounded by the planes n . x <= d (n unit, outwards; the floor and ceiling among them).
std::vector<Eigen::Vector3f> lidarScan(const std::vector<std::pair<Vector3, double>>& bounds, Rng& rng) {
  std::vector<Eigen::Vector3f> points;
  for (int beam = 0; beam < 16; ++beam) {
    const double elevation = (-15.0 + 2.0 * beam) * M_PI / 180;
    for (int step = 0; step < 180; ++step) {
      const double azimuth = step * 2.0 * M_PI / 180;
      const Vector3 ray(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                        std::sin(elevation));
      double range = 1e9;
      for (const auto& [n, d] : bounds) {
        if (n.dot(ray) > 0) range = std::min(range, d / n.dot(ray));
      }
      points.push_back(((range + 0.01 * rng.normal()) * ray).cast<float>());
    }
  }
  return points;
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

namespace strata {

// In a round room of many narrow wall facets (an atrium, a stairwell), the rings 1 degree above and below the
// sensor stay within a level RANSAC band for 2.9 m of range: on every facet that close they form a level "plane"
// at the sensor's height. The points' own surfaces (the facets) show it is not one. Every level plane found is
// the floor or the ceiling.
TEST(PlaneExtractor, NoPlaneAcrossTheRingsOnWalls) {
  int phantoms = 0, phantoms_unchecked = 0, slabs = 0;
  for (int trial = 0; trial < 10; ++trial) {
    Rng rng(100 + trial);
    const int facets = 16 + 2 * trial;
    const double radius = rng.uniform(2, 2.8), floor = -rng.uniform(0.5, 1.5), ceiling = floor + 2.7;
    const Vector2 centre(rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5));  // the sensor off the room's centre
    std::vector<std::pair<Vector3, double>> bounds{{Vector3::UnitZ(), ceiling}, {-Vector3::UnitZ(), -floor}};
    for (int i = 0; i < facets; ++i) {
      const double angle = 2 * M_PI * i / facets;
      const Vector3 n(std::cos(angle), std::sin(angle), 0);
      bounds.emplace_back(n, radius + n.head<2>().dot(centre));
    }
    const auto points = lidarScan(bounds, rng);
    // Level planes (n . x + d = 0) other than the floor and ceiling; each found slab counts.
    auto count = [&](const std::vector<PlaneObservation>& planes, int* phantom, int* slab) {
      for (const PlaneObservation& p : planes) {
        if (std::abs(p.plane.normal().z()) < std::cos(10 * M_PI / 180)) continue;
        const double height = -p.plane.distance() / p.plane.normal().z();
        const bool is_slab = std::abs(height - floor) < 0.1 || std::abs(height - ceiling) < 0.1;
        ++*(is_slab ? slab : phantom);
      }
    };
    int unused = 0;
    count(extractPlanes(points), &phantoms, &slabs);
    PlaneExtractorOptions unchecked;
    unchecked.surface_radius = 0;
    count(extractPlanes(points, unchecked), &phantoms_unchecked, &unused);
  }
  EXPECT_EQ(phantoms, 0);
  EXPECT_GE(phantoms_unchecked, 5);  // the check is what keeps them out
  EXPECT_GT(slabs, 0);               // and it keeps the floor and ceiling
}

}  // namespace strata
