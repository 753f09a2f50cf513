// Node-for-node and factor-for-factor equality of two scene graphs, with doubles compared bit for bit.
#pragma once

#include <cstring>
#include <typeinfo>

#include <gtest/gtest.h>

#include "strata/graph/scene_graph.h"

namespace strata::testing {

inline bool sameBits(const double* a, const double* b, int n) { return std::memcmp(a, b, sizeof(double) * n) == 0; }

inline std::vector<double> residualAtGraph(const FactorGraph& g, const Factor& f) {
  std::vector<const double*> values;
  for (Key k : f.keys()) values.push_back(g.parameters(k));
  std::vector<double> r(f.residualDimension());
  EXPECT_TRUE(f.evaluate(values.data(), r.data(), nullptr));
  return r;
}

inline void expectSameBox(const AlignedBox3& a, const AlignedBox3& b, Key k) {
  EXPECT_EQ(a.isEmpty(), b.isEmpty()) << k;
  if (!a.isEmpty() && !b.isEmpty()) {
    EXPECT_TRUE(sameBits(a.min().data(), b.min().data(), 3) && sameBits(a.max().data(), b.max().data(), 3)) << k;
  }
}

// Hierarchy and attributes, doubles bit for bit.
inline void expectSameNode(const SceneNode& na, const SceneNode& nb) {
  const Key k = na.key;
  EXPECT_EQ(na.key, nb.key);
  EXPECT_EQ(na.parent, nb.parent) << k;
  EXPECT_EQ(na.children, nb.children) << k;
  ASSERT_EQ(na.attributes.index(), nb.attributes.index()) << k;
  if (const PlaneNode* pa = na.find<PlaneNode>()) {
    EXPECT_EQ(pa->kind, nb.find<PlaneNode>()->kind) << k;
    expectSameBox(pa->extent, nb.find<PlaneNode>()->extent, k);
  }
  if (const ObjectNode* oa = na.find<ObjectNode>()) {
    EXPECT_EQ(oa->class_name, nb.find<ObjectNode>()->class_name) << k;
    expectSameBox(oa->box, nb.find<ObjectNode>()->box, k);
  }
  if (const RoomNode* ra = na.find<RoomNode>()) {
    const RoomNode& rb = *nb.find<RoomNode>();
    EXPECT_EQ(ra->kind, rb.kind) << k;
    EXPECT_EQ(ra->walls.pairs, rb.walls.pairs) << k;
    EXPECT_TRUE(sameBits(&ra->walls.along_min, &rb.walls.along_min, 1) &&
                sameBits(&ra->walls.along_max, &rb.walls.along_max, 1))
        << k;
    EXPECT_TRUE(sameBits(ra->use.data(), rb.use.data(), static_cast<int>(kRoomUses))) << k;
    EXPECT_EQ(ra->outline_walls, rb.outline_walls) << k;
    ASSERT_EQ(ra->outline.size(), rb.outline.size()) << k;
    for (std::size_t i = 0; i < ra->outline.size(); ++i) {
      EXPECT_TRUE(sameBits(ra->outline[i].data(), rb.outline[i].data(), 2)) << k << " outline corner " << i;
    }
  }
}

inline void expectSameSceneGraph(const SceneGraph& a, const SceneGraph& b) {
  const FactorGraph &ga = a.graph(), &gb = b.graph();
  ASSERT_EQ(ga.keys(), gb.keys());
  for (Key k : ga.keys()) {
    ASSERT_EQ(ga.type(k), gb.type(k)) << k;
    EXPECT_TRUE(sameBits(ga.parameters(k), gb.parameters(k), ambientSize(ga.type(k)))) << k;
    EXPECT_EQ(ga.isConstant(k), gb.isConstant(k)) << k;
  }
  ASSERT_EQ(ga.factorCount(), gb.factorCount());
  auto ia = ga.factors().begin(), ib = gb.factors().begin();
  for (std::size_t i = 0; i < ga.factorCount(); ++i, ++ia, ++ib) {
    const Factor &fa = *ia->second, &fb = *ib->second;
    ASSERT_EQ(typeid(fa), typeid(fb)) << "factor " << i;
    EXPECT_EQ(fa.keys(), fb.keys()) << "factor " << i;
    EXPECT_EQ(fa.loss().kind, fb.loss().kind) << "factor " << i;
    EXPECT_EQ(fa.loss().scale, fb.loss().scale) << "factor " << i;
    const std::vector<double> ra = residualAtGraph(ga, fa), rb = residualAtGraph(gb, fb);
    EXPECT_TRUE(sameBits(ra.data(), rb.data(), static_cast<int>(ra.size()))) << "factor " << i;
  }
  ASSERT_EQ(a.nodeCount(), b.nodeCount());
  for (Layer layer :
       {Layer::Building, Layer::Floor, Layer::Room, Layer::Plane, Layer::Object, Layer::Landmark, Layer::Pose}) {
    ASSERT_EQ(a.nodes(layer), b.nodes(layer));
    for (Key k : a.nodes(layer)) {
      expectSameNode(a.node(k), b.node(k));
    }
  }
  ASSERT_EQ(a.doors().size(), b.doors().size());
  for (std::size_t i = 0; i < a.doors().size(); ++i) {
    EXPECT_EQ(a.doors()[i].a, b.doors()[i].a);
    EXPECT_EQ(a.doors()[i].b, b.doors()[i].b);
    EXPECT_TRUE(sameBits(a.doors()[i].position.data(), b.doors()[i].position.data(), 3));
  }
}

}  // namespace strata::testing
