// Lossless JSON round trips of scene graphs, and clear errors (file and line) on malformed files.
#include "strata/io/scene_graph_json.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "hand_made_scene.h"
#include "scene_graph_equality.h"
#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/graph/between_factor.h"
#include "strata/graph/chordal_between_factor.h"
#include "strata/graph/coplanar_factor.h"
#include "strata/graph/keyframe_floor_factor.h"
#include "strata/graph/pose_object_factor.h"
#include "strata/graph/pose_plane_factor.h"
#include "strata/graph/prior_factor.h"
#include "strata/graph/reprojection_factor.h"
#include "strata/io/scene_graph_dot.h"

namespace strata {
namespace {

// The hand-made scene plus one factor of every other type, values with full-precision noise, losses and a constant.
SceneGraph everyKindOfFactor() {
  testing::HandMadeScene scene;
  SceneGraph g = std::move(scene.g);
  FactorGraph& f = g.graph();
  Rng rng(3);
  f.setPose3(X(1), SE3(SO3::exp(rng.normal3(0.3)), rng.normal3(2.0)));
  f.setConstant(X(0));
  Matrix6 info6 = Matrix6::Identity() * rng.uniform(1, 100);
  info6(0, 1) = info6(1, 0) = 0.1 / 3;
  const SE3 z(SO3::exp(rng.normal3(0.2)), rng.normal3(1.0));
  f.emplace<BetweenFactorSE3>(X(0), X(1), z, info6);
  f.emplace<ChordalBetweenFactorSE3>(X(0), X(1), z, 1.0 / 3, 7.0 / 11);
  f.emplace<PriorFactorSE3>(X(1), z, info6);
  auto plane =
      std::make_shared<PosePlaneFactor>(X(1), P(0), Plane3(rng.normal3(1.0), 2.0 / 3), Matrix3::Identity() * 400);
  plane->setLoss(RobustLoss::huber(2.0 / 3));
  f.add(plane);
  auto floor = std::make_shared<KeyframeFloorFactor>(X(1), F(0), 0.03);
  floor->setLoss(RobustLoss::cauchy(1.5));
  f.add(floor);
  f.addPose2(X(10), Pose2(0.1, 0.2, 1.0 / 3));
  f.addPose2(X(11), Pose2(1.0 / 7, -0.2, -2.5));
  f.emplace<BetweenFactorSE2>(X(10), X(11), Pose2(1, 2, 0.3), Matrix3::Identity() * 3.3);
  f.emplace<ChordalBetweenFactorSE2>(X(10), X(11), Pose2(1, 2, 0.3), 2.2, 0.7);
  f.emplace<PriorFactorSE2>(X(10), Pose2(0.1, 0.2, 1.0 / 3), Matrix3::Identity());
  f.setPoint3(R(0), Vector3(1.0 / 3, 2.0 / 7, -0.0));
  f.emplace<CoplanarFactor>(P(0), P(12), 0.01, 0.05);
  f.addPoint3(O(4), Vector3(1.5, -2.0 / 3, 0.45));
  f.emplace<PoseObjectFactor>(X(1), O(4), Vector3(2.0 / 3, 1, -0.7), Matrix3::Identity() * 44.4);
  const SE3 T_body_camera(SO3::exp(Vector3(0.1, -0.2, 0.3)), Vector3(0.2, 0, 0.5));
  f.addPoint3(L(9), f.pose3(X(1)) * T_body_camera * Vector3(0.3, 1.0 / 7, 4.2));  // in front of the camera
  auto view = std::make_shared<ReprojectionFactor>(X(1), L(9), Vector2(320.25, 1.0 / 3),
                                                   PinholeCamera{520, 510, 319.5, 239.5}, T_body_camera, 0.7, 0.36);
  view->setLoss(RobustLoss::huber(2.0));
  f.add(view);
  return g;
}

std::string replaceFirst(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

std::string errorOf(const std::string& text) {
  try {
    sceneGraphFromJson(text, "scene.json");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(SceneGraphJson, RoundTripIsLosslessAndStable) {
  const SceneGraph g = everyKindOfFactor();
  const std::string text = sceneGraphToJson(g);
  const SceneGraph back = sceneGraphFromJson(text, "memory");
  testing::expectSameSceneGraph(g, back);
  EXPECT_EQ(sceneGraphToJson(back), text);
  EXPECT_EQ(back.roomAt(Vector3(2, 2, 1)), R(0));  // the queries work on what was loaded
}

TEST(SceneGraphJson, SavesAtomicallyAndLoadsFromAFile) {
  const auto dir = std::filesystem::temp_directory_path() / "strata_scene_graph_json_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "scene.json").string();
  const SceneGraph g = everyKindOfFactor();
  saveSceneGraph(g, path);
  testing::expectSameSceneGraph(g, loadSceneGraph(path));
  for (const auto& entry : std::filesystem::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "scene.json");
  EXPECT_THROW(loadSceneGraph((dir / "missing.json").string()), IoError);
  EXPECT_THROW(saveSceneGraph(g, (dir / "no_such_dir" / "scene.json").string()), IoError);
}

TEST(SceneGraphJson, MalformedFilesNameTheLineAndTheProblem) {
  const std::string good = sceneGraphToJson(everyKindOfFactor());
  std::istringstream lines(good);
  std::string line;
  std::size_t first_factor_line = 0, n = 0;
  while (std::getline(lines, line)) {
    ++n;
    if (first_factor_line == 0 && line.find("\"type\":\"RoomPlanesFactor\"") != std::string::npos)
      first_factor_line = n;
  }
  ASSERT_GT(first_factor_line, 0u);
  const std::string at_factor = "scene.json:" + std::to_string(first_factor_line) + ": ";

  EXPECT_NE(errorOf(good.substr(0, good.size() / 2)).find("scene.json:"), std::string::npos);  // truncated
  EXPECT_NE(errorOf("[1, 2]").find("not a strata-scene-graph file"), std::string::npos);
  EXPECT_NE(errorOf(replaceFirst(good, "\"version\": 2", "\"version\": 3")).find("version 3 is not supported"),
            std::string::npos);
  std::string e = errorOf(replaceFirst(good, "\"type\":\"RoomPlanesFactor\"", "\"type\":\"WormholeFactor\""));
  EXPECT_NE(e.find(at_factor + "unknown factor type 'WormholeFactor'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"centre_sigma\":", "\"centre_sigmx\":"));
  EXPECT_NE(e.find(at_factor + "missing number 'centre_sigma'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"keys\":[\"r0\",\"p0\"", "\"keys\":[\"r0\",\"p77\""));
  EXPECT_NE(e.find(at_factor), std::string::npos) << e;  // a dangling key
  EXPECT_NE(e.find("p77"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"type\":\"Scalar\",\"value\":[1.2]", "\"type\":\"Scalar\",\"value\":[1.2,3]"));
  EXPECT_NE(e.find("'value' needs 1 numbers"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"type\":\"Point3\"", "\"type\":\"Quaternion\""));
  EXPECT_NE(e.find("unknown variable type 'Quaternion'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"children\":[\"f0\",\"f1\"]", "\"children\":[\"f0\",\"f1\",\"r0\"]"));
  EXPECT_NE(e.find("two parents"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"type\":\"Scalar\",\"value\":[1.2]", "\"type\":\"Scalar\",\"value\":[null]"));
  EXPECT_NE(e.find("non-number"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"weight\":0.36", "\"weight\":0"));
  EXPECT_NE(e.find("weight must be positive"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"camera\":[520.0,510.0,319.5,239.5]", "\"camera\":[520.0,510.0]"));
  EXPECT_NE(e.find("'camera' needs 4 numbers"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"kind\":\"corridor\"", "\"kind\":\"ballroom\""));
  EXPECT_NE(e.find("unknown room kind 'ballroom'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"kind\":\"wall\"", "\"kind\":\"door\""));
  EXPECT_NE(e.find("unknown plane kind 'door'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"class\":\"chair\"", "\"klass\":\"chair\""));
  EXPECT_NE(e.find("missing string 'class'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"extent\":[", "\"extent\":[1,"));
  EXPECT_NE(e.find("'extent' needs 6 numbers"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"pairs\":[[\"p0\"", "\"pairs\":[[\"x0\""));
  EXPECT_NE(e.find("wall x0 of room"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"outline\":[[", "\"outline\":[[\"a\","));
  EXPECT_NE(e.find("an outline corner is [x, y]"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"outline\":[", "\"outline\":7,\"was\":["));
  EXPECT_NE(e.find("a room outline is a list of 3 to"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"use\":{\"", "\"use\":{\"ballroom\":0.5,\""));
  EXPECT_NE(e.find("unknown room use 'ballroom'"), std::string::npos) << e;
  e = errorOf(replaceFirst(good, "\"offsets\":[", "\"offsets\":[1.0,"));
  EXPECT_NE(e.find("'offsets' needs 3 numbers"), std::string::npos) << e;
}

// Version 1 said what a node is in a free-text label; it reads into the same typed attributes ("plane": a plane
// not classified yet).
// Found by the scene-graph fuzzer (fuzz/): a number beyond a double's range escaped as nlohmann-json's out_of_range.
TEST(SceneGraphJson, NumbersBeyondADoubleAreRefused) {
  const std::string good = sceneGraphToJson(everyKindOfFactor());
  const std::string e = errorOf(replaceFirst(good, "\"version\": 2", "\"version\": 5.2e3086525139"));
  EXPECT_NE(e.find("scene.json: not valid JSON"), std::string::npos) << e;
  EXPECT_NE(e.find("5.2e3086525139"), std::string::npos) << e;
}

TEST(SceneGraphJson, ReadsVersionOne) {
  const std::string v1 = R"({
  "format": "strata-scene-graph",
  "version": 1,
  "variables": [
    {"key":"p0","type":"Plane3","value":[1.0,0.0,0.0,0.0]},
    {"key":"p1","type":"Plane3","value":[-1.0,0.0,0.0,4.0]},
    {"key":"p2","type":"Plane3","value":[0.0,0.0,1.0,0.0]},
    {"key":"r0","type":"Point3","value":[2.0,0.0,1.0]}
  ],
  "factors": [],
  "nodes": [
    {"key":"b0","label":"building","parent":null,"children":["r0","p2","o0"]},
    {"key":"r0","label":"stairwell","parent":"b0","children":["p0","p1"],"walls":{"pairs":[["p0","p1"]],"along":[-1.0,3.0]}},
    {"key":"p0","label":"wall","parent":"r0","children":[],"box":[0,-3,0,0,1,3]},
    {"key":"p1","label":"wall","parent":"r0","children":[],"box":[4,-3,0,4,1,3]},
    {"key":"p2","label":"plane","parent":"b0","children":[]},
    {"key":"o0","label":"chair","parent":"b0","children":[],"box":[1,0,0,2,1,1]},
    {"key":"x0","label":"keyframe","parent":null,"children":[]}
  ],
  "doors": []
}
)";
  const SceneGraph g = sceneGraphFromJson(v1, "v1.json");
  EXPECT_EQ(g.get<RoomNode>(R(0)).kind, RoomKind::Stairwell);
  EXPECT_EQ(g.get<RoomNode>(R(0)).walls.pairs, (std::vector<std::pair<Key, Key>>{{P(0), P(1)}}));
  EXPECT_EQ(g.get<PlaneNode>(P(0)).kind, PlaneKind::Wall);
  EXPECT_EQ(g.get<PlaneNode>(P(1)).extent.max(), Vector3(4, 1, 3));
  EXPECT_EQ(g.get<PlaneNode>(P(2)).kind, PlaneKind::Other);
  EXPECT_TRUE(g.get<PlaneNode>(P(2)).extent.isEmpty());
  EXPECT_EQ(g.get<ObjectNode>(O(0)).class_name, "chair");
  EXPECT_NE(g.find<KeyframeNode>(X(0)), nullptr);
  EXPECT_NEAR(g.area(R(0)), 16, 1e-12);
  EXPECT_EQ(g.objectsIn(B(0), "chair"), std::vector<Key>{O(0)});
  // Saved again, it is version 2 and reads back the same.
  const std::string v2 = sceneGraphToJson(g);
  EXPECT_NE(v2.find("\"version\": 2"), std::string::npos);
  testing::expectSameSceneGraph(g, sceneGraphFromJson(v2, "v2.json"));
  const std::string bad = replaceFirst(v1, "\"label\":\"stairwell\"", "\"label\":\"attic\"");
  EXPECT_NE(errorOf(bad).find("unknown room kind 'attic'"), std::string::npos) << errorOf(bad);
}

TEST(SceneGraphDot, DrawsTheHierarchyAndDoors) {
  std::ostringstream out;
  writeSceneGraphDot(out, everyKindOfFactor());
  const std::string dot = out.str();
  EXPECT_EQ(dot.rfind("digraph scene_graph {", 0), 0u);
  EXPECT_NE(dot.find("\"f0\" -> \"r0\";"), std::string::npos);
  EXPECT_NE(dot.find("\"r0\" -> \"o0\";"), std::string::npos);
  EXPECT_NE(dot.find("\"r0\" -> \"r2\" [style=dashed"), std::string::npos);
  EXPECT_NE(dot.find("1 keyframes"), std::string::npos);
  EXPECT_NE(dot.find("16 m2"), std::string::npos);
  EXPECT_EQ(dot.substr(dot.size() - 2), "}\n");
}

}  // namespace strata
