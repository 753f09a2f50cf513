// The mapper on the small synthetic scene: planes and floors must beat odometry and find the walls.
#include "strata/mapping/mapper.h"

#include <limits>

#include <gtest/gtest.h>

#include "sim_mapping.h"
#include "strata/core/angles.h"
#include "strata/core/errors.h"
#include "strata/place/vocabulary.h"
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
  const std::unique_ptr<Mapper> mapped = testing::mapDataset(d, options);
  Mapper& mapper = *mapped;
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

// A keyframe the mapper cannot take is refused with a reason before any layer changes: the map goes on as if it
// had never been given.
TEST(Mapper, RefusesABadKeyframeAndKeepsTheMap) {
  Mapper mapper;
  KeyframeInput in;
  in.objects.push_back({Vector3(1, 0, 0), Matrix3::Identity() * 0.01, Vector3::Ones(), {}});
  EXPECT_THROW(mapper.addKeyframe(in), InvalidArgument);  // no class probabilities
  EXPECT_EQ(mapper.keyframes(), 0u);
  in.objects.front().probabilities = {0.9, 0.1};
  mapper.addKeyframe(in);
  in.objects.front().probabilities = {0.8, 0.1, 0.1};
  EXPECT_THROW(mapper.addKeyframe(in), InvalidArgument);  // three classes after two
  in.objects.front().probabilities = {0.8, 0.2};
  in.objects.front().position.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(mapper.addKeyframe(in), InvalidArgument);
  EXPECT_EQ(mapper.keyframes(), 1u);
  EXPECT_EQ(mapper.scene().nodes(Layer::Pose).size(), 1u);
  in.objects.front().position.x() = 1;
  in.odometry = SE3(SO3(), Vector3(0.5, 0, 0));
  mapper.addKeyframe(in);
  EXPECT_EQ(mapper.detectionObjects().size(), 2u);

  // With loop closure, camera features come with every keyframe from the first on.
  MapperOptions with_loops;
  Descriptors words = Descriptors::Random(40, 8);
  KMeansOptions k;
  k.words = 4;
  k.graph_k = 2;
  with_loops.loops.vocabulary = std::make_shared<const Vocabulary>(trainVocabulary(words, k));
  Mapper looped(with_loops);
  looped.addKeyframe(KeyframeInput{});
  KeyframeInput with_camera;
  with_camera.camera = CameraInput{};
  EXPECT_THROW(looped.addKeyframe(with_camera), InvalidArgument);  // late
  EXPECT_EQ(looped.keyframes(), 1u);
}

TEST(Mapper, SameInputSameMap) {
  const sim::Dataset d = sim::simulate(sim::parseScene(sim::builtinSceneYaml("small"), "small")).dataset;
  auto run = [&] { return testing::mapDataset(d, MapperOptions{}, 60)->poses(); };
  const auto a = run(), b = run();
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].translation(), b[k].translation());
    EXPECT_EQ(a[k].rotation().quaternion().coeffs(), b[k].rotation().quaternion().coeffs());
  }
}

}  // namespace strata

namespace strata {
namespace {

// A wall facing -x at x = position in the sensor frame, from y0 to y1 and 1 m below to 1.6 m above the sensor,
// plus the floor 1 m below (so the scan looks like a room's).
std::vector<Eigen::Vector3f> wallScan(double position, double y0, double y1) {
  std::vector<Eigen::Vector3f> scan;
  for (double y = y0; y <= y1; y += 0.05) {
    for (double z = -1.0; z <= 1.6; z += 0.05) scan.emplace_back(position, y, z);
  }
  for (double x = 0.5; x < position; x += 0.1) {
    for (double y = y0; y <= y1; y += 0.1) scan.emplace_back(x, y, -1.0);
  }
  return scan;
}

std::size_t planesFacing(const Mapper& mapper, const Vector3& normal) {
  std::size_t n = 0;
  for (const MapPlane& p : mapper.planes()) n += p.plane.normal().dot(normal) > 0.99;
  return n;
}

// The robot sees a wall at x = 5 from y = -3 to 0, walks to (6, 1.2) through its line (`through`) or sideways to
// (0, 1.2), comes back to (0, 1.2) and sees a second wall at x = `second` from y = `from` to `from` + 3.
void walkPastAWall(Mapper& mapper, double second, double from, bool through) {
  KeyframeInput in;
  in.scan = wallScan(5.0, -3.0, 0.0);
  mapper.addKeyframe(in);
  in.scan = {};
  in.odometry = SE3(SO3(), through ? Vector3(6, 1.2, 0) : Vector3(0, 1.2, 0));
  mapper.addKeyframe(in);
  in.scan = wallScan(second, from - 1.2, from + 1.8);
  in.odometry = SE3(SO3(), through ? Vector3(-6, 0, 0) : Vector3::Zero());
  mapper.addKeyframe(in);
}

}  // namespace

// Two parallel walls 0.2 m apart (a partition offset at a corridor) are two planes, by the Mahalanobis gate; the
// same wall seen again 2 cm off is one.
TEST(Mapper, AssociationGateTellsOffsetWallsApart) {
  MapperOptions options;
  options.layers = MapperLayers::Planes;
  for (const double second : {5.2, 5.02}) {
    Mapper mapper(options);
    KeyframeInput in;
    in.scan = wallScan(5.0, -3.0, 0.0);
    mapper.addKeyframe(in);
    in.scan = wallScan(second, 0.2, 3.2);
    mapper.addKeyframe(in);
    EXPECT_EQ(planesFacing(mapper, -Vector3::UnitX()), second > 5.1 ? 2u : 1u) << "second wall at x = " << second;
  }
  // With a prediction trusted to 0.15 m only, the offset walls fall inside the gate: the gate is what decides.
  options.planes.association_distance_sigma = 0.15;
  Mapper loose(options);
  KeyframeInput in;
  in.scan = wallScan(5.0, -3.0, 0.0);
  loose.addKeyframe(in);
  in.scan = wallScan(5.2, 0.2, 3.2);
  loose.addKeyframe(in);
  EXPECT_EQ(planesFacing(loose, -Vector3::UnitX()), 1u);
}

// Past a stretch of a wall's line that the robot walked through (a corridor between two rooms' walls, wider than
// planes.association_gap), a patch is another wall, however near its offset: walls on either side of a corridor may be
// a few centimetres out of line, which a drifted pose cannot tell from in line (bench/dynamic busy seed 7: a room's
// wall took a patch of the wall across, 27 cm out of line and 6 cm by the drifted pose). Without the walk through (the
// wall may run on behind what hid it) the gate alone decides, so that the patch pulls a drifted pose back.
TEST(Mapper, AWallPastWhereTheRobotWalkedIsAnotherPlane) {
  MapperOptions options;
  options.layers = MapperLayers::Planes;
  options.planes.association_distance_sigma = 0.15;
  const auto facing = [&](const MapperOptions& o, double second, double from, bool through) {
    Mapper mapper(o);
    walkPastAWall(mapper, second, from, through);
    return planesFacing(mapper, -Vector3::UnitX());
  };
  EXPECT_EQ(facing(options, 5.15, 2.5, true), 2u) << "out of line past the walk through";
  EXPECT_EQ(facing(options, 5.06, 2.5, true), 2u) << "6 cm off past the walk through";
  EXPECT_EQ(facing(options, 5.0, 2.5, true), 2u) << "in line past the walk through";
  EXPECT_EQ(facing(options, 5.15, 2.5, false), 1u) << "out of line, no walk through: the gate decides";
  EXPECT_EQ(facing(options, 5.15, 0.2, true), 1u) << "beside it (0.2 m): the gate decides";
  options.planes.association_gap = 10;
  EXPECT_EQ(facing(options, 5.15, 2.5, true), 1u) << "the walk through a gap narrower than association_gap";
}

// Two planes of one floor facing the same way within merge_distance are one (the duplicates' merge), but not two
// walls on either side of a stretch of their line the robot walked through: association keeps them apart, and so
// must the merge, or the two become one plane at the next revision.
TEST(Mapper, TwoWallsInLineAcrossAWalkedGapAreNotMerged) {
  MapperOptions options;
  options.layers = MapperLayers::Full;
  options.revision_interval = 4;  // the merge runs at keyframe 3
  const auto facing = [&](bool through) {
    Mapper mapper(options);
    walkPastAWall(mapper, 5.06, 2.5, through);  // 6 cm out of line
    KeyframeInput again;                        // standing still, seeing the second wall again
    again.scan = wallScan(5.06, 1.3, 4.3);
    mapper.addKeyframe(again);
    return planesFacing(mapper, -Vector3::UnitX());
  };
  EXPECT_EQ(facing(true), 2u) << "across the walked gap";
  // Without the walk through, the gate and the merge both take the second patch as the first wall.
  EXPECT_EQ(facing(false), 1u);
}

// After mapping, no two planes of one floor are the same surface (duplicates are merged).
TEST(Mapper, LeavesNoDuplicatedPlanes) {
  const MapperRun r = runSmall(MapperLayers::Full);
  for (std::size_t i = 0; i < r.planes.size(); ++i) {
    for (std::size_t j = i + 1; j < r.planes.size(); ++j) {
      const MapPlane &a = r.planes[i], &b = r.planes[j];
      const bool same = a.floor == b.floor && a.plane.normal().dot(b.plane.normal()) > std::cos(deg2rad(3)) &&
                        std::abs(a.plane.distance() - b.plane.distance()) < 0.08 &&
                        a.extent_min.z() < b.extent_max.z() && b.extent_min.z() < a.extent_max.z();
      EXPECT_FALSE(same) << a.key << " and " << b.key;
    }
  }
}

}  // namespace strata
