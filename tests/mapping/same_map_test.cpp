// The mapper's map of `small` (no loop closure) against the map the mapper made before it was split into layers,
// saved then in the scene-graph JSON of version 1 (tests/fixtures/small_map_v1.json, its factors left out for
// size): node by node and variable by variable, the same map. A change that alters what the mapper builds shows
// here, and the version-1 reader is checked on a whole real map.
#include <gtest/gtest.h>

#include <cmath>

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
  } else if (const ObjectNode* o = saved.find<ObjectNode>()) {
    EXPECT_EQ(o->class_name, mapped.find<ObjectNode>()->class_name) << k;
    EXPECT_TRUE(nearBox(o->box, mapped.find<ObjectNode>()->box)) << k;
  }
}

}  // namespace

TEST(SameMap, SmallIsMappedAsBeforeTheLayers) {
  const SceneGraph saved = loadSceneGraph(testing::fixturePath("small_map_v1.json"));
  const sim::Dataset d = sim::simulate(sim::sceneByNameOrPath("small")).dataset;
  // The rooms of any shape came after the layers (and change the map by design); the rest must not have moved.
  MapperOptions options;
  options.rooms.free_space_rooms = false;
  const eval::MapperRun run = eval::runMapper(d, options);
  const SceneGraph& mapped = run.scene;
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

}  // namespace strata
