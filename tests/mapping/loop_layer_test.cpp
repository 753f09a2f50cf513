// The loop layer's last validation (finishAll, then settle): with a delay it runs on its own thread beside the
// mapper's global solve, and settle() says whether its verdict changed which loops are in the map.
#include "loop_layer.h"

#include <gtest/gtest.h>

#include "strata/core/random.h"
#include "strata/graph/between_factor.h"

namespace strata {
namespace {

constexpr int kPoses = 60;

SE3 truePose(int k) { return SE3(SO3(), Vector3(0.5 * k, 0, 0)); }

// A straight run of poses with odometry as noisy as its information says, in the map and in the layer's chain.
void addChain(FactorGraph& graph, LoopLayer& layer) {
  Rng rng(3);
  Vector6 sigma;
  sigma << 0.02, 0.02, 0.02, 0.003, 0.003, 0.003;  // 2 cm and 0.2 degrees per step
  const Matrix6 info = sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  for (int k = 0; k < kPoses; ++k) {
    graph.addPose3(X(k), truePose(k));
    if (k == 0) continue;
    Vector6 noise;
    for (int i = 0; i < 6; ++i) noise[i] = sigma[i] * rng.normal();
    const SE3 odometry = truePose(k - 1).between(truePose(k)) * SE3::exp(noise);
    graph.emplace<BetweenFactorSE3>(X(k - 1), X(k), odometry, info);
    layer.addOdometry(odometry, info);
  }
  graph.setConstant(X(0));
}

// A loop measured with the noise its information says (1 cm, 0.6 degrees), times `error`.
MapLoop loop(int match, int query, const SE3& error = SE3()) {
  static Rng rng(7);
  Vector6 noise;
  for (int i = 0; i < 6; ++i) noise[i] = 0.01 * rng.normal();
  MapLoop l;
  l.match = match;
  l.query = query;
  l.T_match_query = truePose(match).between(truePose(query)) * SE3::exp(noise) * error;
  l.information = 1e4 * Matrix6::Identity();
  return l;
}

const SE3 kOff(SO3(), Vector3(0.5, 0, 0));

void addTrueLoops(LoopLayer& layer) {
  for (int i = 0; i < 8; ++i) layer.add(loop(i, 35 + i));
  for (int i = 16; i < 25; ++i) {
    if (i != 20) layer.add(loop(i, 35 + i));
  }
}

LoopLayerOptions delayed() {
  LoopLayerOptions o;
  o.closer.delay = 10;
  return o;
}

}  // namespace

TEST(LoopLayerSettle, AWrongLastLoopIsSwitchedOffByTheFinalVerdict) {
  FactorGraph graph;
  LoopLayer layer(delayed(), graph);
  addChain(graph, layer);
  addTrueLoops(layer);
  // Half a metre off: within the gate, which weighs it against the 35 steps of odometry between its keyframes alone,
  // but the true loops beside it (19 -> 54, 21 -> 56) contradict it.
  layer.add(loop(20, 55, kOff));
  layer.finishAll();
  ASSERT_FALSE(layer.loops().back().rejected) << "the gate already caught it: the test tests nothing";
  const std::size_t factors = graph.factors().size();
  EXPECT_TRUE(layer.settle());
  EXPECT_TRUE(layer.loops().back().rejected);
  EXPECT_EQ(graph.factors().size(), factors - 1);
  for (std::size_t i = 0; i + 1 < layer.loops().size(); ++i) EXPECT_FALSE(layer.loops()[i].rejected) << i;
  EXPECT_FALSE(layer.settle());  // nothing more to wait for
}

TEST(LoopLayerSettle, TrueLoopsLeaveTheMapAsItIs) {
  FactorGraph graph;
  LoopLayer layer(delayed(), graph);
  addChain(graph, layer);
  addTrueLoops(layer);
  layer.add(loop(20, 55));
  layer.finishAll();
  EXPECT_FALSE(layer.settle());
  for (const MapLoop& l : layer.loops()) EXPECT_FALSE(l.rejected);
}

TEST(LoopLayerSettle, InlineTheFinalValidationIsDoneByFinishAll) {
  FactorGraph graph;
  LoopLayerOptions o = delayed();
  o.closer.delay = 0;
  LoopLayer layer(o, graph);
  addChain(graph, layer);
  addTrueLoops(layer);
  layer.add(loop(20, 55, kOff));
  layer.finishAll();
  EXPECT_TRUE(layer.loops().back().rejected);
  EXPECT_FALSE(layer.settle());
}

}  // namespace strata
