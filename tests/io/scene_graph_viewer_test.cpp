#include "strata/io/scene_graph_viewer.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hand_made_scene.h"
#include "strata/graph/between_factor.h"

namespace strata {
namespace {

using nlohmann::json;

json viewOf(const SceneGraph& g, const ViewerTruth* truth = nullptr) {
  return json::parse(sceneGraphViewJson(g, truth));
}

const json& byKey(const json& list, const std::string& key) {
  for (const json& e : list) {
    if (e.at("key") == key) return e;
  }
  throw std::runtime_error("no " + key);
}

TEST(SceneGraphView, DrawsEveryLayerOfAKnownScene) {
  testing::HandMadeScene scene;
  const json v = viewOf(scene.g);
  EXPECT_EQ(v["format"], "strata-scene-view");
  ASSERT_EQ(v["floors"].size(), 2u);
  EXPECT_EQ(v["floors"][0]["key"], "f0");  // ranked by elevation: the lowest wall bottom of what they hold
  EXPECT_DOUBLE_EQ(v["floors"][0]["elevation"].get<double>(), 0.0);
  EXPECT_EQ(v["floors"][1]["key"], "f1");
  EXPECT_DOUBLE_EQ(v["floors"][1]["elevation"].get<double>(), 3.2);
  EXPECT_EQ(v["rooms"].size(), 5u);
  EXPECT_EQ(v["walls"].size(), 17u);
  EXPECT_EQ(v["objects"].size(), 3u);
  EXPECT_EQ(v["keyframes"].size(), 2u);
  EXPECT_EQ(v["buildings"], json::array({"b0"}));

  const json& r0 = byKey(v["rooms"], "r0");
  EXPECT_EQ(r0["kind"], "room");
  EXPECT_NEAR(r0["area"].get<double>(), 16.0, 1e-9);
  EXPECT_NEAR(r0["center"][0].get<double>(), 2.0, 1e-9);
  EXPECT_EQ(r0["objects"], 2);
  EXPECT_EQ(byKey(v["rooms"], "r3")["floor"], 1);
  const json& l_room = byKey(v["rooms"], "r4");
  EXPECT_NEAR(l_room["area"].get<double>(), 5.8 * 6 - 3 * 3, 1e-9);
  EXPECT_NEAR(l_room["use"]["meeting"].get<double>(), 0.7, 1e-12);
  EXPECT_EQ(byKey(v["rooms"], "r2")["kind"], "corridor");

  // The wall x = 0 of r0 (p0): from (0, 0, 0) to (0, 4, 3), facing +x.
  const json& wall = byKey(v["walls"], "p0");
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(wall["from"][i].get<double>(), (Vector3(0, 0, 0))[i], 1e-9) << i;
    EXPECT_NEAR(wall["to"][i].get<double>(), (Vector3(0, 4, 3))[i], 1e-9) << i;
  }
  EXPECT_EQ(wall["room"], "r0");

  const json& chair = byKey(v["objects"], "o2");
  EXPECT_EQ(chair["class"], "chair");
  EXPECT_EQ(chair["room"], "r1");
  EXPECT_NEAR(chair["size"][0].get<double>(), 0.6, 1e-9);
  EXPECT_EQ(byKey(v["keyframes"], "x1")["room"], "r2");

  // The hierarchy: b0 -> f0, f1; floors -> rooms; rooms -> objects (not keyframes or walls).
  const json h = v["hierarchy"];
  EXPECT_EQ(h.size(), 2u + 5u + 3u);
  EXPECT_NE(std::find(h.begin(), h.end(), json::array({"r0", "o0"})), h.end());
  EXPECT_NE(std::find(h.begin(), h.end(), json::array({"f1", "r3"})), h.end());
  EXPECT_TRUE(v["truth"].is_null());
}

TEST(SceneGraphView, LoopClosuresAreBetweenFactorsOfKeyframesThatAreNotConsecutive) {
  testing::HandMadeScene scene;
  for (int i = 2; i < 6; ++i) scene.g.graph().addPose3(X(i), SE3(SO3(), Vector3(i, 1, 1.2)));
  for (int i = 2; i < 6; ++i) scene.g.addNode(X(i), R(0));
  for (int i = 0; i < 5; ++i) scene.g.graph().emplace<BetweenFactorSE3>(X(i), X(i + 1), SE3(), Matrix6::Identity());
  scene.g.graph().emplace<BetweenFactorSE3>(X(5), X(1), SE3(), Matrix6::Identity());
  const json v = viewOf(scene.g);
  EXPECT_EQ(v["keyframes"].size(), 6u);
  EXPECT_EQ(v["keyframes"][5]["key"], "x5");  // in keyframe order
  EXPECT_EQ(v["loops"], json::parse(R"([["x5", "x1"]])"));
}

TEST(SceneGraphView, AFloorCountsItsRoomsOnly) {
  testing::HandMadeScene scene;
  scene.g.graph().addPose3(X(9), SE3(SO3(), Vector3(1, 1, 1.2)));
  scene.g.addNode(X(9), F(0));  // a keyframe right under the floor, as the mapper puts those outside rooms
  const json v = viewOf(scene.g);
  EXPECT_EQ(v["floors"][0]["rooms"], 4);  // r0, r1, r2 and the L-room r4
  EXPECT_EQ(v["floors"][1]["rooms"], 1);
}

TEST(SceneGraphView, LeavesOutWhatHasNoPlace) {
  testing::HandMadeScene scene;
  scene.g.setAttributes(O(0), ObjectNode{"chair", AlignedBox3()});  // no box and no variable: nowhere to draw
  scene.g.addNode(R(9), RoomNode{}, F(0));                          // no walls and no outline: no footprint
  const json v = viewOf(scene.g);
  EXPECT_EQ(v["objects"].size(), 2u);
  EXPECT_EQ(v["rooms"].size(), 5u);
}

TEST(SceneGraphView, CarriesTheGroundTruth) {
  testing::HandMadeScene scene;
  ViewerTruth truth;
  truth.rooms.push_back({"kitchen", "room", 3.0, {{0, 0}, {2, 0}, {2, 2}}});
  truth.objects.push_back({"chair", Vector3(1, 2, 3), Vector3(0.5, 0.5, 1), 0.25});
  truth.trajectory = {Vector3(0, 0, 1), Vector3(1, 0, 1)};
  const json t = viewOf(scene.g, &truth)["truth"];
  EXPECT_EQ(t["rooms"][0]["name"], "kitchen");
  EXPECT_DOUBLE_EQ(t["rooms"][0]["z"].get<double>(), 3.0);
  EXPECT_EQ(t["rooms"][0]["footprint"].size(), 3u);
  EXPECT_DOUBLE_EQ(t["objects"][0]["yaw"].get<double>(), 0.25);
  EXPECT_EQ(t["trajectory"].size(), 2u);
}

TEST(SceneGraphViewerPage, IsOneFileThatFetchesNothing) {
  testing::HandMadeScene scene;
  const std::string page = sceneGraphViewerPage(scene.g, "hand <made>");
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("@STRATA_"), std::string::npos);  // every marker filled
  EXPECT_NE(page.find("<title>hand &lt;made&gt; - Strata scene graph</title>"), std::string::npos);
  EXPECT_NE(page.find("OrbitControls"), std::string::npos);
  EXPECT_NE(page.find("WebGLRenderer"), std::string::npos);
}

TEST(SceneGraphViewerPage, NamesCannotEndItsScripts) {
  testing::HandMadeScene scene;
  scene.g.setAttributes(O(0), ObjectNode{"</script><script>alert(1)</script>@STRATA_THREE@",
                                         AlignedBox3(Vector3(0, 0, 0), Vector3(1, 1, 1))});
  const std::string page = sceneGraphViewerPage(scene.g, "t");
  const std::size_t data = page.find("<script id=\"strata-view\"");
  ASSERT_NE(data, std::string::npos);
  const std::size_t end = page.find("</script>", data);
  const std::string embedded = page.substr(page.find('>', data) + 1, end - page.find('>', data) - 1);
  const json v = json::parse(embedded);  // the whole view, intact
  EXPECT_EQ(byKey(v["objects"], "o0")["class"], "</script><script>alert(1)</script>@STRATA_THREE@");
}

}  // namespace
}  // namespace strata
