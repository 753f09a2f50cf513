// The room layer on hand-made walls: a wall mapped as two planes a few centimetres apart pairs with the facing wall
// twice (two detections of one room), and the layer keeps one room for the place, the same one on every detection;
// a room in which the robot climbed over half a storey is a stairwell, however high the storey; a corridor crossed on
// two floors, with a keyframe on each that odometry noise lifted off its floor, is not.
#include "room_layer.h"

#include <gtest/gtest.h>

#include "strata/mapping/room_detector.h"

namespace strata {
namespace {

// A wall facing `normal` (into the room) through `at`, its patch from lo to hi; its plane a variable of `graph`.
MapPlane wall(FactorGraph& graph, Key key, const Vector3& normal, const Vector3& at, const Vector3& lo,
              const Vector3& hi) {
  MapPlane p;
  p.key = key;
  p.plane = Plane3::fromPointNormal(at, normal);
  p.extent_min = lo;
  p.extent_max = hi;
  p.kind = PlaneKind::Wall;
  p.sensor_height = 1.2;
  graph.addPlane3(key, p.plane);
  return p;
}

// The four walls of [x0, x1] x [y0, y1] on `floor`, keys P(first) on.
std::vector<MapPlane> box(FactorGraph& graph, int first, int floor, double x0, double y0, double x1, double y1) {
  std::vector<MapPlane> walls{wall(graph, P(first), {1, 0, 0}, {x0, 0, 0}, {x0, y0, 0}, {x0, y1, 2.7}),
                              wall(graph, P(first + 1), {-1, 0, 0}, {x1, 0, 0}, {x1, y0, 0}, {x1, y1, 2.7}),
                              wall(graph, P(first + 2), {0, 1, 0}, {0, y0, 0}, {x0, y0, 0}, {x1, y0, 2.7}),
                              wall(graph, P(first + 3), {0, -1, 0}, {0, y1, 0}, {x0, y1, 0}, {x1, y1, 2.7})};
  for (MapPlane& w : walls) w.floor = floor;
  return walls;
}

// Keyframes at the path's positions (level, facing +x), each added to the floors as it comes.
void walk(SceneGraph& scene, FloorLayer& floors, const std::vector<Vector3>& path) {
  for (std::size_t k = 0; k < path.size(); ++k) {
    scene.graph().addPose3(X(k), SE3(SO3(), path[k]));
    scene.addNode(X(k), B(0));
    floors.addKeyframe(k);
  }
}

}  // namespace

TEST(RoomLayer, AWallMappedTwiceMakesOneRoom) {
  SceneGraph scene;
  scene.addNode(B(0));
  FactorGraph& g = scene.graph();
  // The room [0, 5] x [0, 4]; its west wall also as a second plane 3 cm into the room. Floors are not tracked.
  const std::vector<MapPlane> planes{wall(g, P(0), {1, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 4, 2.7}),
                                     wall(g, P(1), {-1, 0, 0}, {5, 0, 0}, {5, 0, 0}, {5, 4, 2.7}),
                                     wall(g, P(2), {0, 1, 0}, {0, 0, 0}, {0, 0, 0}, {5, 0, 2.7}),
                                     wall(g, P(3), {0, -1, 0}, {0, 4, 0}, {0, 4, 0}, {5, 4, 2.7}),
                                     wall(g, P(4), {1, 0, 0}, {0.03, 0, 0}, {0.03, 0, 0}, {0.03, 4, 2.7})};
  RoomLayerOptions options;
  options.free_space_rooms = false;
  ASSERT_EQ(detectRooms(planes, options.detection).size(), 2u) << "the detector pairs each west plane";
  const FloorLayer floors(FloorLayerOptions{}, false, scene);
  RoomLayer rooms(options, scene, floors);
  rooms.detect(planes, 0);
  ASSERT_EQ(scene.nodes(Layer::Room).size(), 1u);
  const Key room = scene.nodes(Layer::Room).front();
  EXPECT_NEAR(scene.area(room), 20.0, 0.2);
  rooms.detect(planes, 0);
  EXPECT_EQ(scene.nodes(Layer::Room), (std::vector<Key>{room}));  // the same room again, not the other detection
}

TEST(RoomLayer, ARoomTheRobotClimbsHalfAStoreyInIsAStairwell) {
  SceneGraph scene;
  scene.addNode(B(0));
  FactorGraph& g = scene.graph();
  FloorLayer floors(FloorLayerOptions{}, true, scene);
  // Floor 0 at 1.2 m, stairs in the room [0, 6] x [0, 4] climbing to floor 1 at 4.3 m (a 3.1 m storey, twice the
  // floors' minimum separation): four keyframes on the stairs, two of them higher than 1.5 m above floor 0.
  const std::vector<Vector3> path{{1, 1, 1.2},      {1.5, 1, 1.2},  {2, 1, 1.2}, {2.6, 1.5, 1.83}, {3.2, 2, 2.47},
                                  {3.8, 2.5, 3.08}, {4.4, 3, 3.70}, {5, 3, 4.3}, {5.5, 3, 4.3}};
  walk(scene, floors, path);
  ASSERT_EQ(floors.count(), 2u);
  RoomLayerOptions options;
  options.free_space_rooms = false;
  RoomLayer rooms(options, scene, floors);
  rooms.detect(box(g, 0, 0, 0, 0, 6, 4), path.size());
  ASSERT_EQ(scene.nodes(Layer::Room).size(), 1u);
  rooms.placeKeyframes(path.size());
  EXPECT_EQ(scene.get<RoomNode>(scene.nodes(Layer::Room).front()).kind, RoomKind::Stairwell);
}

TEST(RoomLayer, KeyframesThatNoiseLiftsOffTheirFloorsDoNotMakeACorridorAStairwell) {
  SceneGraph scene;
  scene.addNode(B(0));
  FactorGraph& g = scene.graph();
  FloorLayer floors(FloorLayerOptions{}, true, scene);
  // The corridor [0, 10] x [0, 2] walked at 1.2 m on floor 0 and at 4.3 m on floor 1 (the stairs between them
  // beyond its east end); on each floor one keyframe 0.1 m higher than its neighbours (more than level_step), so
  // that it and the next one count as off the floor.
  std::vector<Vector3> path;
  for (int i = 0; i <= 10; ++i) path.push_back({0.5 + 0.9 * i, 1, i == 5 ? 1.3 : 1.2});
  for (int i = 1; i <= 5; ++i) path.push_back({10 + 1.0 * i, 1, 1.2 + 0.62 * i});
  for (int i = 10; i >= 0; --i) path.push_back({0.5 + 0.9 * i, 1, i == 5 ? 4.4 : 4.3});
  walk(scene, floors, path);
  ASSERT_EQ(floors.count(), 2u);
  ASSERT_LT(floors.floorOf(5), 0) << "the lifted keyframe on floor 0 counts as off it";
  RoomLayerOptions options;
  options.free_space_rooms = false;
  RoomLayer rooms(options, scene, floors);
  rooms.detect(box(g, 0, 0, 0, 0, 10, 2), path.size());
  ASSERT_EQ(scene.nodes(Layer::Room).size(), 1u);
  rooms.placeKeyframes(path.size());
  EXPECT_NE(scene.get<RoomNode>(scene.nodes(Layer::Room).front()).kind, RoomKind::Stairwell);
}

}  // namespace strata
