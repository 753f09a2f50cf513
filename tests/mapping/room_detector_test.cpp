#include "strata/mapping/room_detector.h"

#include <gtest/gtest.h>

#include "strata/sim/metrics.h"

namespace strata {
namespace {

// A wall plane facing `normal` (into the room) through point `at`, its patch from lo to hi.
MapPlane wall(const Vector3& normal, const Vector3& at, const Vector3& lo, const Vector3& hi) {
  MapPlane p;
  p.plane = Plane3::fromPointNormal(at, normal);
  p.extent_min = lo;
  p.extent_max = hi;
  p.kind = PlaneKind::Wall;
  p.floor = 0;
  return p;
}

// The four walls of the box [x0, x1] x [y0, y1], facing inwards.
std::vector<MapPlane> box(double x0, double y0, double x1, double y1) {
  return {wall({1, 0, 0}, {x0, 0, 0}, {x0, y0, 0}, {x0, y1, 2.7}),
          wall({-1, 0, 0}, {x1, 0, 0}, {x1, y0, 0}, {x1, y1, 2.7}),
          wall({0, 1, 0}, {0, y0, 0}, {x0, y0, 0}, {x1, y0, 2.7}),
          wall({0, -1, 0}, {0, y1, 0}, {x0, y1, 0}, {x1, y1, 2.7})};
}

}  // namespace

TEST(RoomDetector, FourWallsMakeOneRoom) {
  const auto rooms = detectRooms(box(0, 0, 5, 4));
  ASSERT_EQ(rooms.size(), 1u);
  EXPECT_NEAR(sim::polygonArea(rooms[0].footprint), 20.0, 1e-9);
  EXPECT_TRUE(rooms[0].center.isApprox(Vector2(2.5, 2), 1e-9));
}

TEST(RoomDetector, APartitionMakesTwoRoomsNotThree) {
  auto planes = box(0, 0, 10, 4);
  // A partition at x = 6: two faces, one into each room.
  planes.push_back(wall({-1, 0, 0}, {5.9, 0, 0}, {5.9, 0, 0}, {5.9, 4, 2.7}));
  planes.push_back(wall({1, 0, 0}, {6.1, 0, 0}, {6.1, 0, 0}, {6.1, 4, 2.7}));
  const auto rooms = detectRooms(planes);
  ASSERT_EQ(rooms.size(), 2u);
  double area = 0;
  for (const auto& r : rooms) area += sim::polygonArea(r.footprint);
  EXPECT_NEAR(area, 5.9 * 4 + 3.9 * 4, 1e-9);
}

TEST(RoomDetector, ParallelWallsAloneAreNoRoomAndNarrowGapsAreRejected) {
  auto planes = box(0, 0, 5, 4);
  planes.pop_back();
  planes.pop_back();  // only the x pair left
  EXPECT_TRUE(detectRooms(planes).empty());
  EXPECT_TRUE(detectRooms(box(0, 0, 1.0, 4)).empty());  // 1 m: narrower than min_width
  EXPECT_TRUE(detectRooms({}).empty());
}

}  // namespace strata
