// The scene graph the mapper builds, against the simulator's ground truth: rooms and their queries on `small`, and
// the lossless JSON round trip of a whole `office` map.
#include <gtest/gtest.h>

#include "scene_graph_equality.h"
#include "sim_mapping.h"
#include "strata/io/scene_graph_json.h"
#include "strata/mapping/mapper.h"
#include "strata/sim/metrics.h"
#include "strata/sim/simulator.h"

namespace strata {
namespace {

struct Mapped {
  sim::Dataset dataset;
  std::unique_ptr<Mapper> mapper;
};

Mapped mapScene(const std::string& name) {
  Mapped m{sim::simulate(sim::parseScene(sim::builtinSceneYaml(name), name)).dataset, nullptr};
  const sim::Dataset& d = m.dataset;
  m.mapper = testing::mapDataset(d, MapperOptions{});
  m.mapper->optimizeGlobal();
  return m;
}

const Mapped& small() {
  static const Mapped m = mapScene("small");
  return m;
}

double iou(const std::vector<Vector2>& a, const std::vector<Vector2>& b) {
  const double inter = sim::intersectionArea(a, b);
  return inter / (sim::polygonArea(a) + sim::polygonArea(b) - inter);
}

// The map's room whose footprint overlaps the gt room best (IoU >= 0.5), if any.
std::optional<Key> mapRoomOf(const SceneGraph& g, const sim::GroundTruth::Room& truth) {
  for (Key r : g.nodes(Layer::Room)) {
    if (iou(g.footprint(r), truth.footprint) >= 0.5) return r;
  }
  return std::nullopt;
}

}  // namespace

TEST(MappedSceneGraph, EveryRoomIsFoundAndAnswersWhereAPointIs) {
  const SceneGraph& g = small().mapper->scene();
  const sim::GroundTruth& truth = *small().dataset.truth;
  ASSERT_EQ(g.nodes(Layer::Floor).size(), 1u);
  EXPECT_EQ(g.parent(F(0)), B(0));
  for (const auto& room : truth.rooms) {
    const std::optional<Key> mapped = mapRoomOf(g, room);
    ASSERT_TRUE(mapped) << room.name;
    EXPECT_EQ(g.floorOf(*mapped), F(0));
    EXPECT_EQ(g.get<RoomNode>(*mapped).kind, room.type == "corridor" ? RoomKind::Corridor : RoomKind::Room)
        << room.name;
    // The gt centre at sensor height is in that room; its area is the gt's to within the walls' thickness.
    const Vector3 centre(room.center.x(), room.center.y(), g.position(*mapped).z());
    EXPECT_EQ(g.roomAt(centre), mapped) << room.name;
    EXPECT_NEAR(g.area(*mapped), sim::polygonArea(room.footprint), 0.2 * sim::polygonArea(room.footprint)) << room.name;
  }
}

TEST(MappedSceneGraph, KeyframesAreInTheirRoomsAndDoorsJoinTheRoomsWalkedBetween) {
  const SceneGraph& g = small().mapper->scene();
  const sim::GroundTruth& truth = *small().dataset.truth;
  std::size_t agree = 0, in_rooms = 0;
  for (std::size_t k = 0; k < truth.poses.size(); ++k) {
    const int gt_room = truth.keyframe_room[k];
    if (gt_room < 0) continue;
    ++in_rooms;
    const std::optional<Key> mapped = mapRoomOf(g, truth.rooms[gt_room]);
    agree += mapped && g.parent(X(k)) == mapped;
  }
  EXPECT_GE(static_cast<double>(agree), 0.9 * in_rooms) << agree << " of " << in_rooms;
  // Every gt door between two rooms the robot walked between is a path of two rooms in the map.
  for (const auto& door : truth.doors) {
    const auto a = mapRoomOf(g, truth.rooms[door.room_a]), b = mapRoomOf(g, truth.rooms[door.room_b]);
    ASSERT_TRUE(a && b);
    const auto adjacent = g.adjacentRooms(*a);
    EXPECT_NE(std::find(adjacent.begin(), adjacent.end(), *b), adjacent.end());
    if (g.path(*a, *b).size() == 2) continue;
    EXPECT_FALSE(g.path(*a, *b).empty()) << "rooms of door at " << door.center.transpose() << " are not connected";
  }
  EXPECT_FALSE(g.doors().empty());
}

// The whole office map (every layer, about 1600 keyframes and 40 000 factors) survives save and load bit for bit.
TEST(MappedSceneGraph, OfficeMapRoundTripsThroughJsonLosslessly) {
  const Mapped office = mapScene("office");
  const SceneGraph& g = office.mapper->scene();
  EXPECT_EQ(g.nodes(Layer::Floor).size(), 2u);
  EXPECT_GE(g.nodes(Layer::Room).size(), 18u);
  // Merged duplicates are gone from the map's planes, the scene graph and the factor graph alike.
  const std::vector<MapPlane> planes = office.mapper->planes();
  EXPECT_EQ(g.nodes(Layer::Plane).size(), planes.size());
  for (const MapPlane& p : planes) EXPECT_TRUE(g.hasNode(p.key) && g.graph().contains(p.key)) << p.key;
  const std::string text = sceneGraphToJson(g);
  const SceneGraph back = sceneGraphFromJson(text, "office.json");
  testing::expectSameSceneGraph(g, back);
  EXPECT_EQ(sceneGraphToJson(back), text);
  EXPECT_EQ(back.graph().objective(), g.graph().objective());
}

}  // namespace strata
