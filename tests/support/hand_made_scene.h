// A scene graph built by hand whose query answers are known:
//   floor f0 (travel height 1.2): rooms r0 = [0,4]x[0,4] and r1 = [4.2,8]x[0,4] share the wall at x = 4..4.2;
//   corridor r2 = [0,8]x[4.2,6] runs along x above them, doors r0-r2 and r1-r2; walls are 0..3 m high.
//   an L-shaped room r4 on f0: [8.2,14]x[0,6] without [11,14]x[3,6] (an outline about its centre, tied to three of
//   its walls by a RoomWallsFactor); door r1-r4.
//   floor f1 (travel height 4.2): room r3 = [0,4]x[0,4], walls 3.2..6.2 m.
//   keyframes x0 at (2,2,1.2) in r0, x1 at (5,5,1.2) in r2; objects o0 chair and o1 table in r0, o2 chair in r1.
#pragma once

#include "strata/graph/floor_room_factor.h"
#include "strata/graph/room_planes_factor.h"
#include "strata/graph/room_walls_factor.h"
#include "strata/graph/scene_graph.h"

namespace strata::testing {

class HandMadeScene {
 public:
  HandMadeScene() {
    g.addNode(B(0));
    addFloor(0, 1.2);
    addFloor(1, 4.2);
    addRoom(R(0), F(0), 0, 4, 0, 4, 0, 3);
    addRoom(R(1), F(0), 4.2, 8, 0, 4, 0, 3);
    addCorridor(R(2), F(0), 4.2, 6, 0, 8, 0, 3);
    addRoom(R(3), F(1), 0, 4, 0, 4, 3.2, 6.2);
    addLRoom();
    g.addDoor({R(0), R(2), Vector3(2, 4.1, 1)});
    g.addDoor({R(1), R(4), Vector3(8.1, 2, 1)});
    g.addDoor({R(1), R(2), Vector3(6, 4.1, 1)});
    addKeyframe(0, Vector3(2, 2, 1.2), R(0));
    addKeyframe(1, Vector3(5, 5, 1.2), R(2));
    addObject(0, "chair", Vector3(1, 1, 0.5), R(0));
    addObject(1, "table", Vector3(3, 3, 0.4), R(0));
    addObject(2, "chair", Vector3(6, 2, 0.5), R(1));
  }

  SceneGraph g;

 private:
  void addFloor(int i, double height) {
    g.graph().addScalar(F(i), height);
    g.addNode(F(i), B(0));
  }

  // A wall at n . p + d = 0 facing n, with its observed extent.
  Key addWall(const Vector3& n, double d, const Vector3& lo, const Vector3& hi, Key room) {
    const Key key = P(next_plane_++);
    g.graph().addPlane3(key, Plane3(n, d));
    g.addNode(key, PlaneNode{PlaneKind::Wall, AlignedBox3(lo, hi)}, room);
    return key;
  }

  void addLRoom() {
    const Vector3 centre(10.5, 2.5, 1.2);
    g.graph().addPoint3(R(4), centre);
    const std::vector<Vector2> corners{{8.2, 0}, {14, 0}, {14, 3}, {11, 3}, {11, 6}, {8.2, 6}};
    std::vector<Vector2> outline;
    for (const Vector2& c : corners) outline.push_back(c - centre.head<2>());
    RoomNode node;
    node.outline = outline;
    node.use = {0.1, 0.7, 0.05, 0.05, 0.1, 0, 0};
    g.addNode(R(4), node, F(0));
    const Key west = addWall(Vector3::UnitX(), -8.2, {8.2, 0, 0}, {8.2, 6, 3}, R(4));
    const Key south = addWall(Vector3::UnitY(), 0, {8.2, 0, 0}, {14, 0, 3}, R(4));
    const Key east = addWall(-Vector3::UnitX(), 14, {14, 0, 0}, {14, 3, 3}, R(4));
    g.graph().emplace<RoomWallsFactor>(R(4), std::vector<Key>{west, south, east}, std::vector<double>{2.3, 2.5, 3.5},
                                       0.1);
    node.outline_walls = {west, south, east};
    g.setAttributes(R(4), node);
    g.graph().emplace<FloorRoomFactor>(F(0), R(4), 0.05);
  }

  void addRoom(Key room, Key floor, double x0, double x1, double y0, double y1, double z0, double z1) {
    g.graph().addPoint3(room, Vector3((x0 + x1) / 2, (y0 + y1) / 2, g.graph().scalar(floor)));
    g.addNode(room, RoomNode{RoomKind::Room, {}, {}, {}, {}}, floor);
    const Key w0 = addWall(Vector3::UnitX(), -x0, Vector3(x0, y0, z0), Vector3(x0, y1, z1), room);
    const Key w1 = addWall(-Vector3::UnitX(), x1, Vector3(x1, y0, z0), Vector3(x1, y1, z1), room);
    const Key w2 = addWall(Vector3::UnitY(), -y0, Vector3(x0, y0, z0), Vector3(x1, y0, z1), room);
    const Key w3 = addWall(-Vector3::UnitY(), y1, Vector3(x0, y1, z0), Vector3(x1, y1, z1), room);
    g.setRoomWalls(room, {{{w0, w1}, {w2, w3}}});
    g.graph().emplace<RoomPlanesFactor>(room, std::vector<std::pair<Key, Key>>{{w0, w1}, {w2, w3}}, 0.1, 0.02);
    g.graph().emplace<FloorRoomFactor>(floor, room, 0.05);
  }

  // A corridor along x between the walls y = y0 and y = y1, from x0 to x1.
  void addCorridor(Key room, Key floor, double y0, double y1, double x0, double x1, double z0, double z1) {
    g.graph().addPoint3(room, Vector3((x0 + x1) / 2, (y0 + y1) / 2, g.graph().scalar(floor)));
    g.addNode(room, RoomNode{RoomKind::Corridor, {}, {}, {}, {}}, floor);
    const Key w0 = addWall(Vector3::UnitY(), -y0, Vector3(x0, y0, z0), Vector3(x1, y0, z1), room);
    const Key w1 = addWall(-Vector3::UnitY(), y1, Vector3(x0, y1, z0), Vector3(x1, y1, z1), room);
    // u = (-n_y, n_x) of the first wall's normal (0, 1) is (-1, 0): u . p runs from -x1 to -x0.
    g.setRoomWalls(room, {{{w0, w1}}, -x1, -x0});
    g.graph().emplace<RoomPlanesFactor>(room, std::pair<Key, Key>{w0, w1}, 0.1, 0.02, -(x0 + x1) / 2, 1.0);
    g.graph().emplace<FloorRoomFactor>(floor, room, 0.05);
  }

  void addKeyframe(int i, const Vector3& t, Key room) {
    g.graph().addPose3(X(i), SE3(SO3(), t));
    g.addNode(X(i), room);
  }

  void addObject(int i, const std::string& class_name, const Vector3& centre, Key room) {
    g.addNode(O(i),
              ObjectNode{class_name, AlignedBox3(centre - Vector3::Constant(0.3), centre + Vector3::Constant(0.3))},
              room);
  }

  int next_plane_ = 0;
};

}  // namespace strata::testing
