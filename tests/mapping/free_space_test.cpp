// Rooms from free space on hand-made floors: scans ray cast in 2-D against wall segments (and an island), then
// segmented: an L-shaped room is one region of its shape, two rooms joined by a door are two (whether or not the
// wall between them is in the map), an open hall with an island in it is one, a room people stood across and left
// is one.
#include <gtest/gtest.h>

#include <cmath>

#include "strata/core/errors.h"
#include "strata/mapping/free_space.h"
#include "strata/sim/metrics.h"

namespace strata {
namespace {

using Segments = std::vector<WallSegment>;

// The range along a ray from o in direction d to the first segment, or max_range.
double cast(const Vector2& o, const Vector2& d, const Segments& segments, double max_range) {
  double best = max_range;
  for (const WallSegment& s : segments) {
    const Vector2 e = s.b - s.a;
    const double den = d.x() * e.y() - d.y() * e.x();
    if (std::abs(den) < 1e-12) continue;
    const Vector2 w = s.a - o;
    const double t = (w.x() * e.y() - w.y() * e.x()) / den, u = (w.x() * d.y() - w.y() * d.x()) / den;
    if (t > 1e-9 && u >= 0 && u <= 1) best = std::min(best, t);
  }
  return best;
}

// A scan from each position (the body yawed by 0.3 rad), bins as FreeSpaceOptions has them.
void scanFrom(const std::vector<Vector2>& positions, const Segments& obstacles, std::vector<SE3>* poses,
              std::vector<FreeSpaceScan>* scans, const FreeSpaceOptions& o = {}) {
  for (const Vector2& p : positions) {
    const SE3 pose(SO3::exp(Vector3(0, 0, 0.3)), Vector3(p.x(), p.y(), 1.2));
    FreeSpaceScan s;
    for (int b = 0; b < o.azimuth_bins; ++b) {
      const double a = -M_PI + (b + 0.5) * 2 * M_PI / o.azimuth_bins + 0.3;
      const double r = cast(p, Vector2(std::cos(a), std::sin(a)), obstacles, o.max_range);
      s.range.push_back(static_cast<float>(r < o.max_range ? r : -r));
    }
    poses->push_back(pose);
    scans->push_back(s);
  }
}

// The closed outline of a polygon as segments.
Segments ring(const std::vector<Vector2>& corners) {
  Segments out;
  for (std::size_t i = 0; i < corners.size(); ++i) out.push_back({corners[i], corners[(i + 1) % corners.size()]});
  return out;
}

double iou(const std::vector<Vector2>& a, const std::vector<Vector2>& b) {
  const double inter = sim::intersectionArea(a, b);
  return inter / (sim::polygonArea(a) + sim::polygonArea(b) - inter);
}

}  // namespace

TEST(FreeSpace, AnLShapedRoomIsOneRegionOfItsShape) {
  const std::vector<Vector2> l{{0, 0}, {8, 0}, {8, 4}, {4, 4}, {4, 8}, {0, 8}};
  std::vector<SE3> poses;
  std::vector<FreeSpaceScan> scans;
  scanFrom({{2, 2}, {6, 2}, {2, 6}}, ring(l), &poses, &scans);
  const auto regions = segmentFreeSpace(poses, scans, ring(l));
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_GT(iou(regions[0].outline, l), 0.93);
  EXPECT_NEAR(regions[0].area, 48, 48 * 0.1);
  EXPECT_LE(regions[0].outline.size(), 8u);
}

TEST(FreeSpace, TwoRoomsJoinedByADoorAreTwoRegionsWithOrWithoutTheirWallInTheMap) {
  // Two 5 x 4 rooms side by side; the wall between them at x = 5 has a 0.9 m door at y in [1.5, 2.4].
  const Segments outer = ring({{0, 0}, {10, 0}, {10, 4}, {0, 4}});
  Segments obstacles = outer;
  obstacles.push_back({{5, 0}, {5, 1.5}});
  obstacles.push_back({{5, 2.4}, {5, 4}});
  std::vector<SE3> poses;
  std::vector<FreeSpaceScan> scans;
  scanFrom({{2.5, 2}, {7.5, 2}, {4.5, 2}}, obstacles, &poses, &scans);
  for (const bool wall_mapped : {false, true}) {
    SCOPED_TRACE(wall_mapped ? "wall in the map" : "wall not in the map");
    Segments walls = outer;
    if (wall_mapped) walls.push_back({{5, 0}, {5, 4}});  // a plane's extent spans its doors
    const auto regions = segmentFreeSpace(poses, scans, walls);
    ASSERT_EQ(regions.size(), 2u);
    for (const FreeSpaceRegion& r : regions) {
      const bool west = r.inside.x() < 5;
      const std::vector<Vector2> truth = west ? std::vector<Vector2>{{0, 0}, {5, 0}, {5, 4}, {0, 4}}
                                              : std::vector<Vector2>{{5, 0}, {10, 0}, {10, 4}, {5, 4}};
      EXPECT_GT(iou(r.outline, truth), 0.87) << (west ? "west" : "east");
    }
  }
}

TEST(FreeSpace, AWallOfTheMapThatContinuesAcrossACorridorDoesNotCutIt) {
  // A 12 x 1.8 corridor between two rows of rooms; the rooms' walls at x = 6 on both sides are one plane in the map,
  // whose extent spans the corridor: the scans see through it there for 1.6 m (cells a cell short of the corridor's
  // walls), more than a door. Also turned by 55 degrees, where the wall's cells on the grid lie farther apart.
  for (const double turn : {0.0, 0.96}) {
    SCOPED_TRACE("turned by " + std::to_string(turn) + " rad");
    const Eigen::Rotation2Dd rotation(turn);
    const auto turned = [&](std::vector<Vector2> points) {
      for (Vector2& p : points) p = rotation * p;
      return points;
    };
    const std::vector<Vector2> corridor = turned({{0, 4}, {12, 4}, {12, 5.8}, {0, 5.8}});
    std::vector<SE3> poses;
    std::vector<FreeSpaceScan> scans;
    scanFrom(turned({{1, 4.9}, {4, 4.9}, {8, 4.9}, {11, 4.9}}), ring(corridor), &poses, &scans);
    Segments walls = ring(corridor);
    const std::vector<Vector2> crossing = turned({{6, 0}, {6, 10}});
    walls.push_back({crossing[0], crossing[1]});
    const auto regions = segmentFreeSpace(poses, scans, walls);
    ASSERT_EQ(regions.size(), 1u);
    // As good as without the crossing wall (a cell's margin on either side of 1.8 m costs about 10%).
    const auto uncut = segmentFreeSpace(poses, scans, ring(corridor));
    ASSERT_EQ(uncut.size(), 1u);
    EXPECT_GT(iou(regions[0].outline, corridor), 0.8);
    EXPECT_NEAR(iou(regions[0].outline, corridor), iou(uncut[0].outline, corridor), 0.01);
    // With doors up to 2 m wide, the same wall closes the passage: two regions.
    FreeSpaceOptions wide_doors;
    wide_doors.max_door_width = 2.0;
    EXPECT_EQ(segmentFreeSpace(poses, scans, walls, wide_doors).size(), 2u);
  }
}

TEST(FreeSpace, AnOpenHallWithAnIslandIsOneRegion) {
  const Segments hall = ring({{0, 0}, {12, 0}, {12, 8}, {0, 8}});
  Segments obstacles = hall;
  const Segments island = ring({{5, 3.5}, {7, 3.5}, {7, 4.5}, {5, 4.5}});
  obstacles.insert(obstacles.end(), island.begin(), island.end());
  std::vector<SE3> poses;
  std::vector<FreeSpaceScan> scans;
  scanFrom({{2, 2}, {10, 2}, {10, 6}, {2, 6}, {6, 1.5}}, obstacles, &poses, &scans);
  const auto regions = segmentFreeSpace(poses, scans, hall);
  ASSERT_EQ(regions.size(), 1u);
  EXPECT_GT(iou(regions[0].outline, {{0, 0}, {12, 0}, {12, 8}, {0, 8}}), 0.92);
}

TEST(FreeSpace, ScansAreSummarizedByTheirBand) {
  // A wall point at 1 m above the floor 3 m ahead blocks its bin; a floor point 4 m to the left only frees it.
  const std::vector<Eigen::Vector3f> scan{{3, 0, -0.2f}, {0, 4, -1.2f}};
  const FreeSpaceScan s = summarizeScan(scan, SE3(), 1.2);
  ASSERT_EQ(s.range.size(), 180u);
  const int ahead = 90, left = 135;
  EXPECT_NEAR(s.range[ahead], 3, 1e-6);
  EXPECT_NEAR(s.range[left], -4, 1e-6);
  int seen = 0;
  for (float r : s.range) seen += r != 0;
  EXPECT_EQ(seen, 2);
  EXPECT_THROW(segmentFreeSpace({SE3()}, {}, {}), InvalidArgument);
}

TEST(FreeSpace, ADropEndsTheFreeFloorWhereTheBeamWentThroughTheFloorsLevel) {
  // Ahead: the floor 2 m away, then a point 1 m below the floor 6 m away (down a stairwell's opening): the beam went
  // through the floor's level at 6 * 1.2 / 2.2 m, and the wall behind the opening does not make the floor free.
  // To the left: a point 0.15 m below the floor (noise, a threshold) is floor.
  const std::vector<Eigen::Vector3f> scan{{2, 0, -1.2f}, {6, 0, -2.2f}, {7, 0, -0.5f}, {0, 5, -1.35f}};
  const FreeSpaceScan s = summarizeScan(scan, SE3(), 1.2);
  const int ahead = 90, left = 135;
  EXPECT_NEAR(s.range[ahead], 6 * 1.2 / 2.2, 1e-5);
  EXPECT_NEAR(s.range[left], -5, 1e-6);
  // An obstacle before the drop blocks first.
  const FreeSpaceScan blocked = summarizeScan({{2, 0, -0.5f}, {6, 0, -2.2f}}, SE3(), 1.2);
  EXPECT_NEAR(blocked.range[ahead], 2, 1e-6);
}

TEST(FreeSpace, AnOpeningAFlightOfStairsPassesOverJoinsTheRegionTheRobotStoodIn) {
  // A 6 x 5 landing, and east of it a 3 x 1.3 strip seen through a 0.8 m gap in the wall at x = 6 (as a stairwell's
  // opening is seen past the edge of its drop): the gap is narrower than a door, so the free space cuts them apart.
  Segments walls = ring({{0, 0}, {9, 0}, {9, 1.3}, {6, 1.3}, {6, 5}, {0, 5}});
  walls.push_back({{6, 1.05}, {6, 1.3}});
  Segments obstacles = walls;
  obstacles.push_back({{6, 0}, {6, 0.25}});
  std::vector<SE3> poses;
  std::vector<FreeSpaceScan> scans;
  scanFrom({{1, 0.6}, {3, 0.6}, {5, 0.6}, {2, 3}, {4, 4}}, obstacles, &poses, &scans);
  ASSERT_EQ(segmentFreeSpace(poses, scans, walls).size(), 2u);
  // A flight of stairs from the landing over the strip: the strip, where no keyframe stands, is the stairwell's.
  const std::vector<std::vector<Vector2>> flight{{{4.5, 0.65}, {5.5, 0.65}, {6.5, 0.65}, {7.5, 0.65}}};
  const auto joined = segmentFreeSpace(poses, scans, walls, {}, flight);
  ASSERT_EQ(joined.size(), 1u);
  EXPECT_GT(joined[0].area, 30 + 2);
  // A keyframe standing in the strip makes it floor: a room of its own, whatever the flight.
  scanFrom({{7.5, 0.65}}, obstacles, &poses, &scans);
  EXPECT_EQ(segmentFreeSpace(poses, scans, walls, {}, flight).size(), 2u);
}

TEST(FreeSpace, WherePeopleStoodAndLeftIsFreeAgainWhereTheyStayIsNot) {
  // A 12 x 4 room; a row of people stands across it at x = 6 (a gap of 0.5 m at one end, narrower than a door) while
  // six scans are taken, then walks away and ten more are taken. Their endpoints fell in the row's cells, the later
  // rays passed through them: the room is one region. The other way round (the people arrive after the room was seen
  // empty, and stay while twelve scans are taken): the row cuts the room in two.
  const Segments room = ring({{0, 0}, {12, 0}, {12, 4}, {0, 4}});
  Segments with_people = room;
  with_people.push_back({{6, 0}, {6, 3.5}});
  const std::vector<Vector2> stood_at{{2, 1}, {2, 3}, {4, 2}, {8, 2}, {10, 1}, {10, 3}};
  const std::vector<Vector2> left_at{{1, 2}, {3, 2}, {4, 3}, {5, 1}, {5, 3}, {7, 1}, {7, 3}, {8, 1}, {9, 2}, {11, 2}};
  // scanFrom appends: each sequence is its scans in the order taken.
  std::vector<SE3> left_poses, stay_poses, stood_poses;
  std::vector<FreeSpaceScan> left_scans, stay_scans, stood_scans;
  scanFrom(stood_at, with_people, &left_poses, &left_scans);
  scanFrom(left_at, room, &left_poses, &left_scans);
  const auto left = segmentFreeSpace(left_poses, left_scans, room);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_GT(iou(left[0].outline, {{0, 0}, {12, 0}, {12, 4}, {0, 4}}), 0.9);
  scanFrom(left_at, room, &stay_poses, &stay_scans);
  for (int twice = 0; twice < 2; ++twice) scanFrom(stood_at, with_people, &stay_poses, &stay_scans);
  EXPECT_EQ(segmentFreeSpace(stay_poses, stay_scans, room).size(), 2u);
  // While they stand, the row cuts the room too.
  scanFrom(stood_at, with_people, &stood_poses, &stood_scans);
  EXPECT_EQ(segmentFreeSpace(stood_poses, stood_scans, room).size(), 2u);
}

}  // namespace strata
