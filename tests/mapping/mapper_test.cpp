// The mapper on the small synthetic scene: planes and floors must beat odometry and find the walls.
#include "strata/mapping/mapper.h"

#include <limits>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/sim/metrics.h"
#include "strata/sim/simulator.h"

namespace strata {
namespace {

struct MapperRun {
  double ate = 0, odometry_ate = 0;
  std::vector<MapPlane> planes;
  std::size_t floors = 0;
};

MapperRun runSmall(MapperLayers layers) {
  static const sim::Dataset d = sim::simulate(sim::parseScene(sim::builtinSceneYaml("small"), "small")).dataset;
  MapperOptions options;
  options.layers = layers;
  Mapper mapper(options, d.odometry.front());
  for (std::size_t k = 0; k < d.odometry.size(); ++k) {
    KeyframeInput in;
    if (k > 0) {
      in.odometry = d.odometry[k - 1].between(d.odometry[k]);
      in.odometry_information = Matrix6::Identity() * 1e3;
    }
    in.scan = d.scans[k].points;
    mapper.addKeyframe(in);
  }
  mapper.optimizeGlobal();
  MapperRun r;
  r.ate = sim::absoluteTrajectoryError(mapper.poses(), d.truth->poses).rmse;
  r.odometry_ate = sim::absoluteTrajectoryError(d.odometry, d.truth->poses).rmse;
  r.planes = mapper.planes();
  r.floors = mapper.floors().size();
  return r;
}

}  // namespace

TEST(Mapper, OdometryLayerReproducesTheOdometry) {
  const MapperRun r = runSmall(MapperLayers::Odometry);
  EXPECT_NEAR(r.ate, r.odometry_ate, 1e-6);
  EXPECT_TRUE(r.planes.empty());
}

TEST(Mapper, PlanesAndFloorsCutTheErrorAndFindTheWalls) {
  const MapperRun r = runSmall(MapperLayers::Full);
  EXPECT_LT(r.ate, 0.5 * r.odometry_ate);
  EXPECT_EQ(r.floors, 1u);
  int walls = 0;
  for (const MapPlane& p : r.planes) walls += p.kind == PlaneKind::Wall;
  EXPECT_GE(walls, 10);  // the small scene has 12 wall planes
  EXPECT_LE(walls, 16);
}

TEST(Mapper, RejectsUnknownLayers) { EXPECT_THROW(parseMapperLayers("rooms"), InvalidArgument); }

}  // namespace strata

namespace strata {

TEST(Mapper, SurvivesDegenerateScans) {
  MapperOptions options;
  Mapper mapper(options);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  KeyframeInput in;
  in.scan = {{nan, nan, nan}, {1, 2, 3}};
  EXPECT_NO_THROW(mapper.addKeyframe(in));  // NaN points, too few points for any plane
  in.odometry = SE3(SO3(), Vector3(0.5, 0, 0));
  in.scan.clear();
  EXPECT_NO_THROW(mapper.addKeyframe(in));  // an empty scan
  EXPECT_EQ(mapper.keyframes(), 2u);
  EXPECT_TRUE(mapper.planes().empty());
  EXPECT_TRUE(mapper.pose(1).isApprox(SE3(SO3(), Vector3(0.5, 0, 0)), 1e-9));
}

TEST(Mapper, SameInputSameMap) {
  const sim::Dataset d = sim::simulate(sim::parseScene(sim::builtinSceneYaml("small"), "small")).dataset;
  auto run = [&] {
    Mapper mapper;
    for (std::size_t k = 0; k < 60; ++k) {
      KeyframeInput in;
      if (k > 0) in.odometry = d.odometry[k - 1].between(d.odometry[k]);
      in.odometry_information = Matrix6::Identity() * 1e3;
      in.scan = d.scans[k].points;
      mapper.addKeyframe(in);
    }
    return mapper.poses();
  };
  const auto a = run(), b = run();
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].translation(), b[k].translation());
    EXPECT_EQ(a[k].rotation().quaternion().coeffs(), b[k].rotation().quaternion().coeffs());
  }
}

}  // namespace strata
