// Room shapes: the boundary, outline and rectangles of L, U and T rooms, on hand-drawn cases with known answers.
#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/sim/metrics.h"
#include "strata/sim/room_shape.h"

namespace strata::sim {
namespace {

// An L: a 4 x 2 base with a 2 x 2 arm standing on its west half.
const std::vector<Rect> kL{{0, 0, 4, 2}, {0, 2, 2, 4}};

void expectPolygon(const std::vector<Vector2>& got, const std::vector<Vector2>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_TRUE(got[i].isApprox(want[i], 1e-12)) << "corner " << i;
}

}  // namespace

TEST(RoomShape, ARectangleHasItsFourSidesInOrder) {
  const auto edges = boundaryEdges({{1, 2, 5, 4}});
  ASSERT_EQ(edges.size(), 4u);
  EXPECT_FALSE(edges[0].along_x);  // x = min, looking +x
  EXPECT_EQ(edges[0].coordinate, 1);
  EXPECT_EQ(edges[0].inward, 1);
  EXPECT_EQ(edges[1].coordinate, 5);
  EXPECT_EQ(edges[1].inward, -1);
  EXPECT_TRUE(edges[2].along_x);
  EXPECT_EQ(edges[2].coordinate, 2);
  EXPECT_EQ(edges[3].coordinate, 4);
  EXPECT_EQ(edges[3].begin, 1);
  EXPECT_EQ(edges[3].end, 5);
  expectPolygon(outline({{1, 2, 5, 4}}), {{1, 2}, {5, 2}, {5, 4}, {1, 4}});
}

TEST(RoomShape, AnLHasSixEdgesAndItsSharedSideIsNoWall) {
  const auto edges = boundaryEdges(kL);
  ASSERT_EQ(edges.size(), 6u);
  double perimeter = 0;
  for (const BoundaryEdge& e : edges) perimeter += e.length();
  EXPECT_NEAR(perimeter, 16.0, 1e-12);
  expectPolygon(outline(kL), {{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}});
  EXPECT_NEAR(area(kL), 12.0, 1e-12);
  EXPECT_TRUE(centroid(kL).isApprox(Vector2(5.0 / 3, 5.0 / 3), 1e-12));
  EXPECT_TRUE(contains(kL, {1, 3}));
  EXPECT_FALSE(contains(kL, {3, 3}));
  EXPECT_EQ(partAt(kL, {3, 1}), 0);
  EXPECT_EQ(partAt(kL, {3, 3}), -1);
}

TEST(RoomShape, APolygonIsCutIntoRectanglesThatRebuildIt) {
  // A U opening north, given clockwise: 6 x 4 with a 2 x 2 notch in the middle of its top.
  const std::vector<Vector2> u{{0, 0}, {0, 4}, {2, 4}, {2, 2}, {4, 2}, {4, 4}, {6, 4}, {6, 0}};
  const std::vector<Rect> parts = rectanglesOf(u);
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_NEAR(area(parts), 20.0, 1e-12);
  EXPECT_EQ(outline(parts).size(), 8u);
  EXPECT_NEAR(intersectionArea(outline(parts), u), 20.0, 1e-9);
  // An L given as a polygon: its strips merge into two rectangles.
  EXPECT_EQ(rectanglesOf({{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, 4}, {0, 4}}).size(), 2u);
}

TEST(RoomShape, BadShapesAreRefusedWithTheReason) {
  auto error = [](auto&& f) {
    try {
      f();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error([] { outline({{0, 0, 2, 2}, {1, 1, 3, 3}}, "r"); }).find("overlap"), std::string::npos);
  EXPECT_NE(error([] { outline({{0, 0, 2, 2}, {3, 0, 5, 2}}, "r"); }).find("do not join"), std::string::npos);
  EXPECT_NE(error([] { outline({{0, 0, 2, 2}, {2, 2, 4, 4}}, "r"); }).find("do not join"), std::string::npos);
  // A ring of four rectangles around a hole.
  EXPECT_NE(error([] {
              outline({{0, 0, 3, 1}, {0, 2, 3, 3}, {0, 1, 1, 2}, {2, 1, 3, 2}}, "r");
            }).find("hole"),
            std::string::npos);
  EXPECT_NE(error([] {
              rectanglesOf({{0, 0}, {4, 1}, {4, 4}, {0, 4}}, "r");
            }).find("neither along x nor along y"),
            std::string::npos);
  // A figure eight: its fourth edge crosses its first.
  EXPECT_NE(error([] {
              rectanglesOf({{0, 0}, {4, 0}, {4, 2}, {2, 2}, {2, -2}, {0, -2}}, "r");
            }).find("crosses itself"),
            std::string::npos);
  EXPECT_NE(error([] { outline({}, "r"); }).find("at least one"), std::string::npos);
}

TEST(RoomShape, CollinearSharedPiecesAreOneWall) {
  // A U room whose south side runs along a corridor: the three parts' sides are one 6 m wall.
  const std::vector<Rect> u{{0, 0, 2, 4}, {2, 2, 4, 4}, {4, 0, 6, 4}};
  const std::vector<Rect> flat{{0, 4, 6, 6}};
  const SharedSide s = sharedSide(u, flat);
  ASSERT_TRUE(s.exists);
  EXPECT_TRUE(s.along_x);
  EXPECT_NEAR(s.coordinate, 4, 1e-12);
  EXPECT_NEAR(s.length(), 6, 1e-12);
  EXPECT_FALSE(sharedSide(kL, std::vector<Rect>{{5, 0, 6, 1}}).exists);
}

}  // namespace strata::sim
