// The mapper's map of `small` (no loop closure) against a saved one (tests/fixtures/small_map.json, its factors left
// out for size): node by node and variable by variable, the same map. A change that alters what the mapper builds
// shows here. The map was saved at 9a695a4, when the simulator's rooms began to be furnished for their use (until
// then this compared with tests/fixtures/small_map_v1.json, the map the mapper made before it was split into layers,
// which the version-1 reader still reads here). Saved again at e328e7c, when the global optimization began with a
// large trust region: it stopped at a point up to 7e-6 away in the variables (median 7e-8), with the same nodes,
// rooms, walls and doors. Saved again when the global optimization began to stop once an iteration gains less than
// a unit of chi^2 (OptimizerOptions::objective_tolerance) and to solve by sparse Cholesky: up to 1.4e-3 away (median
// 2.6e-5), the same nodes, rooms, walls and doors. Saved again at 103e10d, when the plane extractor began to refuse
// candidates whose points lie on surfaces facing elsewhere: 4 of the 5 level planes and 2 of the 20 others gone (the
// planes numbered anew), the same rooms, walls, doors and objects; poses up to 2.0 mm away (median 0.54 mm). Saved
// again when the free space's obstacles began to follow their occupancy (people who stood and left no longer leave
// obstacles): the corridor is now the room of its two walls (r8) instead of a free-space outline (r2; its region
// 18.9 m2 instead of 18.8; which of the room layer's rules the difference tipped was not looked into), wall p3 now
// under r4; the other nodes the same, the variables up to 1.7e-6 away (median 1.1e-7); `strata run
// small --loops off` scores the same (rooms F1 1.000, footprint IoU median 0.942, ATE 0.011 m).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "strata/eval/mapper_run.h"
#include "strata/io/scene_graph_json.h"
#include "strata/sim/simulator.h"
#include "test_data.h"

namespace strata {
namespace {

// Bit for bit on one machine; the tolerance only forgives the last bits another CPU's BLAS kernels may give.
bool near(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); }

bool nearBox(const AlignedBox3& a, const AlignedBox3& b) {
  if (a.isEmpty() || b.isEmpty()) return a.isEmpty() == b.isEmpty();
  for (int i = 0; i < 3; ++i) {
    if (!near(a.min()[i], b.min()[i]) || !near(a.max()[i], b.max()[i])) return false;
  }
  return true;
}

void expectSameAttributes(const SceneNode& saved, const SceneNode& mapped) {
  const Key k = saved.key;
  ASSERT_EQ(saved.attributes.index(), mapped.attributes.index()) << k;
  if (const PlaneNode* p = saved.find<PlaneNode>()) {
    EXPECT_EQ(p->kind, mapped.find<PlaneNode>()->kind) << k;
    EXPECT_TRUE(nearBox(p->extent, mapped.find<PlaneNode>()->extent)) << k;
  } else if (const RoomNode* r = saved.find<RoomNode>()) {
    const RoomNode& m = *mapped.find<RoomNode>();
    EXPECT_EQ(r->kind, m.kind) << k;
    EXPECT_EQ(r->walls.pairs, m.walls.pairs) << k;
    EXPECT_TRUE(near(r->walls.along_min, m.walls.along_min) && near(r->walls.along_max, m.walls.along_max)) << k;
    EXPECT_EQ(r->outline_walls, m.outline_walls) << k;
    ASSERT_EQ(r->outline.size(), m.outline.size()) << k;
    for (std::size_t i = 0; i < r->outline.size(); ++i) {
      EXPECT_TRUE(near(r->outline[i].x(), m.outline[i].x()) && near(r->outline[i].y(), m.outline[i].y())) << k;
    }
  } else if (const ObjectNode* o = saved.find<ObjectNode>()) {
    EXPECT_EQ(o->class_name, mapped.find<ObjectNode>()->class_name) << k;
    EXPECT_TRUE(nearBox(o->box, mapped.find<ObjectNode>()->box)) << k;
  }
}

}  // namespace

TEST(SameMap, SmallIsMappedAsSaved) {
  const sim::Dataset d = sim::simulate(sim::sceneByNameOrPath("small")).dataset;
  const eval::MapperRun run = eval::runMapper(d, MapperOptions{});
  const SceneGraph& mapped = run.scene;
  // STRATA_WRITE_FIXTURE=path saves the map; the fixture keeps its "factors" array empty (the test compares the
  // variables and the nodes; the factors would make it eight times larger).
  if (const char* path = std::getenv("STRATA_WRITE_FIXTURE")) saveSceneGraph(mapped, path);
  const SceneGraph saved = loadSceneGraph(testing::fixturePath("small_map.json"));
  ASSERT_EQ(saved.graph().keys(), mapped.graph().keys());
  for (Key k : saved.graph().keys()) {
    ASSERT_EQ(saved.graph().type(k), mapped.graph().type(k)) << k;
    const int n = ambientSize(saved.graph().type(k));
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(near(saved.graph().parameters(k)[i], mapped.graph().parameters(k)[i])) << k << " parameter " << i;
    }
    EXPECT_EQ(saved.graph().isConstant(k), mapped.graph().isConstant(k)) << k;
  }
  ASSERT_EQ(saved.nodeCount(), mapped.nodeCount());
  for (Layer layer : {Layer::Building, Layer::Floor, Layer::Room, Layer::Plane, Layer::Object, Layer::Pose}) {
    ASSERT_EQ(saved.nodes(layer), mapped.nodes(layer));
    for (Key k : saved.nodes(layer)) {
      EXPECT_EQ(saved.node(k).parent, mapped.node(k).parent) << k;
      EXPECT_EQ(saved.node(k).children, mapped.node(k).children) << k;
      expectSameAttributes(saved.node(k), mapped.node(k));
    }
  }
  ASSERT_EQ(saved.doors().size(), mapped.doors().size());
  for (std::size_t i = 0; i < saved.doors().size(); ++i) {
    EXPECT_EQ(saved.doors()[i].a, mapped.doors()[i].a);
    EXPECT_EQ(saved.doors()[i].b, mapped.doors()[i].b);
    EXPECT_TRUE(near(saved.doors()[i].position.x(), mapped.doors()[i].position.x()));
  }
}

TEST(SameMap, TheVersionOneReaderReadsAWholeMap) {
  const SceneGraph v1 = loadSceneGraph(testing::fixturePath("small_map_v1.json"));
  EXPECT_EQ(v1.nodes(Layer::Floor), (std::vector<Key>{F(0)}));
  EXPECT_EQ(v1.nodes(Layer::Room).size(), 5u);  // four rooms and the corridor
  EXPECT_EQ(v1.get<RoomNode>(R(0)).kind, RoomKind::Corridor);
  EXPECT_EQ(v1.get<RoomNode>(R(0)).walls.pairs.size(), 1u);
  EXPECT_EQ(v1.get<RoomNode>(R(1)).walls.pairs.size(), 2u);
  EXPECT_FALSE(v1.nodes(Layer::Object).empty());
  EXPECT_EQ(v1.doors().size(), 5u);
  EXPECT_TRUE(v1.roomAt(v1.position(X(0))));
}

}  // namespace strata
