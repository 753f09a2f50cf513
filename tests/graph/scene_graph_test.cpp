// Every SceneGraph query on the hand-made scene whose answers are known (tests/support/hand_made_scene.h).
#include "strata/graph/scene_graph.h"

#include <gtest/gtest.h>

#include "hand_made_scene.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

using Keys = std::vector<Key>;

class SceneGraphQueries : public ::testing::Test {
 protected:
  testing::HandMadeScene scene;
  SceneGraph& g = scene.g;
};

}  // namespace

TEST_F(SceneGraphQueries, NodesParentAndChildren) {
  EXPECT_EQ(g.nodes(Layer::Room), (Keys{R(0), R(1), R(2), R(3), R(4)}));
  EXPECT_EQ(g.nodes(Layer::Floor), (Keys{F(0), F(1)}));
  EXPECT_EQ(g.nodes(Layer::Plane).size(), 17u);
  EXPECT_EQ(g.parent(R(1)), F(0));
  EXPECT_EQ(g.parent(F(1)), B(0));
  EXPECT_EQ(g.parent(B(0)), std::nullopt);
  EXPECT_EQ(g.children(F(0)), (Keys{R(0), R(1), R(2), R(4)}));
  EXPECT_EQ(g.children(B(0)), (Keys{F(0), F(1)}));
  EXPECT_EQ(g.children(R(0)), (Keys{P(0), P(1), P(2), P(3), X(0), O(0), O(1)}));
  EXPECT_THROW(g.parent(R(9)), InvalidArgument);
}

// Attributes are typed by layer: find gives null for a missing node or another kind, get throws then.
TEST_F(SceneGraphQueries, TypedAttributesWithFindAndGet) {
  EXPECT_EQ(g.get<RoomNode>(R(2)).kind, RoomKind::Corridor);
  EXPECT_EQ(g.get<RoomNode>(R(0)).walls.pairs.size(), 2u);
  EXPECT_EQ(g.get<PlaneNode>(P(0)).kind, PlaneKind::Wall);
  EXPECT_EQ(g.get<ObjectNode>(O(1)).class_name, "table");
  EXPECT_EQ(g.find<RoomNode>(R(9)), nullptr);  // no such node
  EXPECT_EQ(g.find<RoomNode>(P(0)), nullptr);  // not a room
  EXPECT_EQ(g.findNode(R(9)), nullptr);
  EXPECT_EQ(g.findNode(R(0))->parent, F(0));
  EXPECT_THROW(g.get<RoomNode>(P(0)), InvalidArgument);
  EXPECT_THROW(g.get<ObjectNode>(O(9)), InvalidArgument);
  EXPECT_EQ(describe(g.node(R(2))), "corridor");
  EXPECT_EQ(describe(g.node(O(0))), "chair");
  EXPECT_EQ(describe(g.node(X(0))), "keyframe");
  // Attributes of another layer are refused, on adding and on setting.
  EXPECT_THROW(g.addNode(R(7), PlaneNode{}), InvalidArgument);
  EXPECT_THROW(g.setAttributes(P(0), RoomNode{}), InvalidArgument);
  g.setAttributes(R(0), RoomNode{RoomKind::Stairwell, g.get<RoomNode>(R(0)).walls, {}, {}, {}});
  EXPECT_EQ(g.get<RoomNode>(R(0)).kind, RoomKind::Stairwell);
  EXPECT_NEAR(g.area(R(0)), 16, 1e-12);
  g.addNode(R(7), F(0));  // a room of default attributes: no walls, no footprint, no point in it
  EXPECT_EQ(g.get<RoomNode>(R(7)).kind, RoomKind::Room);
  EXPECT_FALSE(g.findFootprint(R(7)));
  EXPECT_EQ(g.roomAt(Vector3(2, 2, 1)), R(0));
}

TEST_F(SceneGraphQueries, RoomAtAPoint) {
  EXPECT_EQ(g.roomAt(Vector3(2, 2, 1)), R(0));
  EXPECT_EQ(g.roomAt(Vector3(6, 2, 1)), R(1));
  EXPECT_EQ(g.roomAt(Vector3(4, 5, 1)), R(2));
  EXPECT_EQ(g.roomAt(Vector3(2, 2, 4.5)), R(3));          // the room above r0
  EXPECT_EQ(g.roomAt(Vector3(4.1, 2, 1)), std::nullopt);  // inside the wall between r0 and r1
  EXPECT_EQ(g.roomAt(Vector3(20, 0, 1)), std::nullopt);
  EXPECT_EQ(g.roomAt(Vector3(6, 2, 4.5)), std::nullopt);  // above r1, where floor 1 has no room
  // With a tolerance, a point in no room goes to the nearest footprint within it; a point inside one stays there.
  EXPECT_EQ(g.roomAt(Vector3(4.05, 2, 1), 0.3), R(0));
  EXPECT_EQ(g.roomAt(Vector3(4.15, 2, 1), 0.3), R(1));
  EXPECT_EQ(g.roomAt(Vector3(4.1, 2, 1), 0.01), std::nullopt);
  EXPECT_EQ(g.roomAt(Vector3(3.95, 2, 1), 0.3), R(0));
  EXPECT_EQ(g.roomAt(Vector3(2, -0.2, 1), 0.3), R(0));
  EXPECT_EQ(g.roomAt(Vector3(2, -0.4, 1), 0.3), std::nullopt);
  EXPECT_EQ(g.roomsAt({Vector3(4.05, 2, 1), Vector3(20, 0, 1)}, 0.3),
            (std::vector<std::optional<Key>>{R(0), std::nullopt}));
}

TEST_F(SceneGraphQueries, FloorOfAnyNode) {
  EXPECT_EQ(g.floorOf(X(1)), F(0));
  EXPECT_EQ(g.floorOf(O(2)), F(0));
  EXPECT_EQ(g.floorOf(P(12)), F(1));
  EXPECT_EQ(g.floorOf(F(1)), F(1));
  EXPECT_EQ(g.floorOf(B(0)), std::nullopt);
}

TEST_F(SceneGraphQueries, ObjectsInARoomByLabel) {
  EXPECT_EQ(g.objectsIn(R(0)), (Keys{O(0), O(1)}));
  EXPECT_EQ(g.objectsIn(R(0), "chair"), (Keys{O(0)}));
  EXPECT_EQ(g.objectsIn(R(1), "table"), Keys{});
  EXPECT_EQ(g.objectsIn(R(3)), Keys{});
}

TEST_F(SceneGraphQueries, NearestNodesOfALayer) {
  EXPECT_EQ(g.nearest(Layer::Object, Vector3(6, 2, 1), 2), (Keys{O(2), O(1)}));
  EXPECT_EQ(g.nearest(Layer::Pose, Vector3(0, 0, 0), 5), (Keys{X(0), X(1)}));
  EXPECT_EQ(g.nearest(Layer::Room, Vector3(2, 2, 4), 1), Keys{R(3)});  // by the centre variable's height
  EXPECT_EQ(g.nearest(Layer::Landmark, Vector3(0, 0, 0), 3), Keys{});
}

TEST_F(SceneGraphQueries, AdjacentRoomsThroughDoorsAndSharedWalls) {
  EXPECT_EQ(g.adjacentRooms(R(0)), (Keys{R(1), R(2)}));        // a wall 0.2 m thick, a door
  EXPECT_EQ(g.adjacentRooms(R(2)), (Keys{R(0), R(1), R(4)}));  // r4 across the wall at x = 8
  EXPECT_EQ(g.adjacentRooms(R(3)), Keys{});                    // over r0, on another floor
  EXPECT_EQ(g.adjacentRooms(R(0), 0.1), (Keys{R(2)}));         // the wall is thicker than the allowed gap
}

TEST_F(SceneGraphQueries, PathStepsThroughDoors) {
  EXPECT_EQ(g.path(R(0), R(1)), (Keys{R(0), R(2), R(1)}));  // not through the shared wall
  EXPECT_EQ(g.path(R(1), R(1)), Keys{R(1)});
  EXPECT_EQ(g.path(R(0), R(3)), Keys{});
}

TEST_F(SceneGraphQueries, FootprintAreaAndBoundingBox) {
  const std::vector<Vector2> fp = g.footprint(R(0));
  ASSERT_EQ(fp.size(), 4u);
  double signed_area = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    signed_area += fp[i].x() * fp[(i + 1) % 4].y() - fp[(i + 1) % 4].x() * fp[i].y();
    EXPECT_TRUE(fp[i].isApprox(Vector2(0, 0)) || fp[i].isApprox(Vector2(4, 0)) || fp[i].isApprox(Vector2(4, 4)) ||
                fp[i].isApprox(Vector2(0, 4)));
  }
  EXPECT_NEAR(signed_area / 2, 16, 1e-12);  // counter-clockwise
  EXPECT_NEAR(g.area(R(0)), 16, 1e-12);
  EXPECT_NEAR(g.area(R(2)), 8 * 1.8, 1e-12);
  const AlignedBox3 room = g.boundingBox(R(3));
  EXPECT_TRUE(room.min().isApprox(Vector3(0, 0, 3.2)) && room.max().isApprox(Vector3(4, 4, 6.2)));
  const AlignedBox3 floor = g.boundingBox(F(0));
  EXPECT_TRUE(floor.min().isApprox(Vector3(0, 0, 0)) && floor.max().isApprox(Vector3(14, 6, 3)));
  EXPECT_TRUE(g.boundingBox(X(1)).min().isApprox(Vector3(5, 5, 1.2)));
  EXPECT_TRUE(g.boundingBox(O(0)).center().isApprox(Vector3(1, 1, 0.5)));
  EXPECT_THROW(g.footprint(F(0)), InvalidArgument);
}

// r4 is an L (an outline about its centre): every query takes it as it is, not its bounding rectangle.
TEST_F(SceneGraphQueries, PolygonRoomsAnswerEveryQuery) {
  const std::vector<Vector2> fp = g.footprint(R(4));
  ASSERT_EQ(fp.size(), 6u);
  EXPECT_NEAR(g.area(R(4)), 5.8 * 6 - 3 * 3, 1e-9);
  EXPECT_EQ(g.roomAt(Vector3(12, 1.5, 1)), R(4));
  EXPECT_EQ(g.roomAt(Vector3(9, 5, 1)), R(4));
  EXPECT_EQ(g.roomAt(Vector3(12.5, 4.5, 1)), std::nullopt);  // in the notch of the L
  EXPECT_EQ(g.adjacentRooms(R(4)), (Keys{R(1), R(2)}));      // along its west wall
  EXPECT_EQ(g.path(R(0), R(4)), (Keys{R(0), R(2), R(1), R(4)}));
  const AlignedBox3 box = g.boundingBox(R(4));
  EXPECT_TRUE(box.min().head<2>().isApprox(Vector2(8.2, 0)) && box.max().head<2>().isApprox(Vector2(14, 6)));
  // The outline moves with the optimized centre.
  g.graph().setPoint3(R(4), Vector3(11.5, 2.5, 1.2));
  EXPECT_EQ(g.roomAt(Vector3(8.5, 1, 1)), std::nullopt);
  EXPECT_EQ(g.roomAt(Vector3(14.5, 1, 1)), R(4));
}

TEST_F(SceneGraphQueries, FootprintFollowsTheOptimizedWalls) {
  g.graph().setPlane3(P(1), Plane3(-Vector3::UnitX(), 5));  // r0's east wall moved out by 1 m
  EXPECT_NEAR(g.area(R(0)), 20, 1e-12);
  EXPECT_EQ(g.roomAt(Vector3(4.1, 2, 1)), R(0));  // was in the wall, now inside r0
  EXPECT_EQ(g.roomAt(Vector3(4.5, 2, 1)), R(1));  // in both: the smaller room wins
}

TEST_F(SceneGraphQueries, DegenerateRoomsAreRejectedWithAReason) {
  // Parallel planes chosen as the second pair: no rectangle.
  g.graph().addPlane3(P(100), Plane3(Vector3::UnitX(), -1));
  g.graph().addPlane3(P(101), Plane3(-Vector3::UnitX(), 3));
  g.graph().addPoint3(R(9), Vector3(2, 2, 1.2));
  g.addNode(R(9), RoomNode{}, F(0));
  g.setRoomWalls(R(9), {{{P(0), P(1)}, {P(100), P(101)}}});
  try {
    g.footprint(R(9));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("parallel"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(g.findFootprint(R(9)));            // the same answer, without an exception
  EXPECT_EQ(g.roomAt(Vector3(2, 2, 1.2)), R(0));  // a room without a footprint holds no point
  EXPECT_THROW(g.setRoomWalls(R(9), {{{P(0), P(999)}}, 0, 1}), InvalidArgument);  // not a plane of the graph
  EXPECT_THROW(g.setRoomWalls(R(9), {{{P(0), P(1)}}, 1, 1}), InvalidArgument);    // empty corridor
  EXPECT_THROW(g.setParent(B(0), F(0)), InvalidArgument);                         // a cycle
  EXPECT_THROW(g.removeNode(R(0)), InvalidArgument);                              // has children
  EXPECT_THROW(g.addDoor({R(0), R(0), Vector3::Zero()}), InvalidArgument);
}

}  // namespace strata
