// MapperOptions are checked when a Mapper is made: an option out of its range is named, with its value.
#include "strata/mapping/mapper_options.h"

#include <limits>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/mapping/mapper.h"

namespace strata {
namespace {

std::string problemWith(const MapperOptions& options) {
  try {
    validate(options);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(MapperOptions, TheDefaultsAreValid) { EXPECT_EQ(problemWith(MapperOptions{}), ""); }

TEST(MapperOptions, AnOptionOutOfRangeIsNamedWithItsValue) {
  MapperOptions o;
  o.planes.loss_scale = -1;
  EXPECT_EQ(problemWith(o), "MapperOptions: planes.loss_scale must be >= 0 (got -1)");
  o = MapperOptions{};
  o.planes.association_gap = -0.5;
  EXPECT_EQ(problemWith(o), "MapperOptions: planes.association_gap must be >= 0 (got -0.5)");
  o = MapperOptions{};
  o.local_window = 0;
  EXPECT_EQ(problemWith(o), "MapperOptions: local_window must be >= 1 (got 0)");
  o = MapperOptions{};
  o.rooms.detection.max_width = 1.0;  // below min_width
  EXPECT_EQ(problemWith(o), "MapperOptions: rooms.detection.max_width must be >= 1.5 (got 1)");
  o = MapperOptions{};
  o.floors.floor_sigma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(problemWith(o), "MapperOptions: floors.floor_sigma must be > 0 (got nan)");
  o = MapperOptions{};
  o.loops.closer.max_dynamic_probability = 1.5;
  EXPECT_EQ(problemWith(o), "MapperOptions: loops.closer.max_dynamic_probability must be in (0, 1] (got 1.5)");
  o = MapperOptions{};
  o.loops.closer.delay = -1;
  EXPECT_EQ(problemWith(o), "MapperOptions: loops.closer.delay must be >= 0 (got -1)");
  o = MapperOptions{};
  o.landmarks.min_views = 1;
  EXPECT_EQ(problemWith(o), "MapperOptions: landmarks.min_views must be >= 2 (got 1)");
  o = MapperOptions{};
  o.planes.extraction.min_inliers = 0;
  EXPECT_EQ(problemWith(o), "MapperOptions: planes.extraction.min_inliers must be >= 3 (got 0)");
  o = MapperOptions{};
  o.planes.extraction.surface_angle_deg = 0;
  EXPECT_EQ(problemWith(o), "MapperOptions: planes.extraction.surface_angle_deg must be in (0, 90] (got 0)");
  o.planes.extraction.surface_angle_deg = 45;
  o.planes.extraction.surface_radius = 0;  // no check
  EXPECT_EQ(problemWith(o), "");
  o = MapperOptions{};
  o.landmarks.person_window = o.local_window - 1;  // a landmark would be reweighed after its stretch's summary
  EXPECT_EQ(problemWith(o), "MapperOptions: landmarks.person_window must be in [0, 13] (got 14)");
  o = MapperOptions{};
  o.landmarks.summary_span = 9;
  EXPECT_EQ(problemWith(o), "MapperOptions: landmarks.summary_span must be in [0, 8] (got 9)");
  o.landmarks.summary_span = 0;  // every landmark in the global problem
  EXPECT_EQ(problemWith(o), "");
  o = MapperOptions{};
  o.landmarks.person_ray_tolerance_deg = -1;
  EXPECT_EQ(problemWith(o), "MapperOptions: landmarks.person_ray_tolerance_deg must be in [0, 45] (got -1)");
  o.landmarks.person_ray_tolerance_deg = 0;  // no ray test
  EXPECT_EQ(problemWith(o), "");
  o.landmarks.person_ray_keyframes = 0;
  EXPECT_EQ(problemWith(o), "MapperOptions: landmarks.person_ray_keyframes must be >= 1 (got 0)");
}

TEST(MapperOptions, TheMapperRefusesOptionsOutOfRange) {
  MapperOptions o;
  o.objects.min_detections = 0;
  EXPECT_THROW(Mapper{o}, InvalidArgument);
}

}  // namespace strata
