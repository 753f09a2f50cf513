// Scene files: the built-in ones parse and build; bad files name the key and the problem.
#include <chrono>

#include <gtest/gtest.h>

#include "strata/core/errors.h"
#include "strata/sim/world.h"

namespace strata::sim {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    const SceneDescription s = parseScene(yaml, "bad.yaml");
    Rng rng(s.seed);
    buildWorld(s, rng);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

const char* kTwoRooms = R"(
name: two
floors:
  - height: 3
    rooms:
      - {name: A, min: [0, 0], size: [4, 3]}
      - {name: B, min: [4, 0], size: [3, 3]}
    doors:
      - {rooms: [A, B], width: 0.9}
)";

}  // namespace

TEST(Scene, BuiltInScenesBuild) {
  for (const std::string& name : builtinSceneNames()) {
    const SceneDescription s = parseScene(builtinSceneYaml(name), name);
    Rng rng(s.seed);
    const World w = buildWorld(s, rng);
    EXPECT_FALSE(w.rooms.empty()) << name;
  }
  EXPECT_THROW(builtinSceneYaml("castle"), InvalidArgument);
}

TEST(Scene, ExplicitRoomsAndDoorsBuild) {
  const SceneDescription s = parseScene(kTwoRooms, "two.yaml");
  Rng rng(1);
  const World w = buildWorld(s, rng);
  ASSERT_EQ(w.rooms.size(), 2u);
  ASSERT_EQ(w.doors.size(), 1u);
  EXPECT_FALSE(w.doors[0].wall_along_x);
  EXPECT_DOUBLE_EQ(w.doors[0].center.x(), 4.0);
  EXPECT_DOUBLE_EQ(w.doors[0].center.y(), 1.5);
}

TEST(Scene, UnknownKeysAreNamed) {
  const std::string e = errorOf("name: x\nfloors:\n  - height: 3\n    romos: []\n");
  EXPECT_NE(e.find("bad.yaml:4: floors[0].romos: unknown key"), std::string::npos) << e;
  EXPECT_NE(errorOf("name: x\ncolour: red\nfloors: [{height: 3, generate: {}}]\n").find("colour: unknown key"),
            std::string::npos);
}

TEST(Scene, NegativeSizesAreNamed) {
  const std::string e = errorOf(R"(
floors:
  - height: 3
    rooms:
      - {name: A, min: [0, 0], size: [4, -3]}
)");
  EXPECT_NE(e.find("floors[0].rooms[0].size: must be positive"), std::string::npos) << e;
  EXPECT_NE(errorOf("floors: [{height: -3, generate: {}}]\n").find("floors[0].height: must be positive"),
            std::string::npos);
}

// A building larger than kMaxBuildingSize is refused when it is read: a room 10^11 m deep once ran past 120 s and
// 9.4 GB in the simulator with no error.
TEST(Scene, SizesBeyondABuildingAreNamedAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  const std::string small = builtinSceneYaml("small");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string yaml = small;
    const std::size_t at = yaml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? yaml : yaml.replace(at, from.size(), to);
  };
  EXPECT_NE(errorOf(replaced("depth: [4.5, 4.5]", "depth: [99999999999, 4.5]"))
                .find("floors[0].generate.depth: must be positive and at most 1000 m"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced("height: 3.0", "height: 99999999")).find("floors[0].height: must be positive and at"),
            std::string::npos);
  EXPECT_NE(errorOf(replaced("length: 12", "length: 1e12")).find("floors[0].generate.length: must be"),
            std::string::npos);
  EXPECT_NE(errorOf("floors: [{height: 3, rooms: [{name: A, min: [1e7, 0], size: [4, 3]}]}]\n")
                .find("floors[0].rooms[0].min: must be within 1000 m of the origin"),
            std::string::npos);
  EXPECT_NE(errorOf("floors: [{height: 3, rooms: [{name: A, polygon: [[0, 0], [4, 0], [4, 1e9], [0, 1e9]]}]}]\n")
                .find("must be within 1000 m of the origin"),
            std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

// Sensors and walks that would ask the simulator for unbounded work are refused when read, each naming its key.
TEST(Scene, SensorsAndWalksBeyondTheSimulatorsLimitsAreNamed) {
  const std::string floors = "floors: [{height: 3, generate: {}}]\n";
  EXPECT_NE(errorOf(floors + "sensors: {lidar: {beams: 100000000}}\n").find("sensors.lidar: beams and"),
            std::string::npos);
  EXPECT_NE(errorOf(floors + "sensors: {lidar: {horizontal_step_deg: 0.000001}}\n").find("points per scan"),
            std::string::npos);
  EXPECT_NE(errorOf(floors + "trajectory: {keyframe_distance: 0.000001}\n")
                .find("trajectory.keyframe_distance: must be between 0.01 and 1000"),
            std::string::npos);
  EXPECT_NE(errorOf(floors + "trajectory: {revisits: 1000000000}\n").find("trajectory.revisits: must be between"),
            std::string::npos);
  EXPECT_NE(errorOf(floors + "sensors: {camera: {words: 1000000000}}\n")
                .find("sensors.camera.words: must be between 1 and 1000000"),
            std::string::npos);
  EXPECT_EQ(errorOf(floors + "sensors: {lidar: {beams: 128, horizontal_step_deg: 0.1}}\n"), "");  // a real lidar
}

TEST(Scene, OverlappingRoomsAreNamed) {
  const std::string e = errorOf(R"(
floors:
  - height: 3
    rooms:
      - {name: A, min: [0, 0], size: [4, 3]}
      - {name: B, min: [3, 1], size: [3, 3]}
)");
  EXPECT_NE(e.find("room 'A'"), std::string::npos) << e;
  EXPECT_NE(e.find("overlaps room 'B'"), std::string::npos) << e;
}

TEST(Scene, DoorWiderThanItsWallIsNamed) {
  std::string yaml = kTwoRooms;
  yaml.replace(yaml.find("width: 0.9"), 10, "width: 3.5");
  const std::string e = errorOf(yaml);
  EXPECT_NE(e.find("floors[0].doors[0].width: 3.5 m is wider than the wall between 'A' and 'B'"), std::string::npos)
      << e;
}

TEST(Scene, DoorsNeedTwoRoomsThatShareAWall) {
  EXPECT_NE(errorOf(R"(
floors:
  - height: 3
    rooms:
      - {name: A, min: [0, 0], size: [4, 3]}
      - {name: B, min: [6, 0], size: [3, 3]}
    doors:
      - {rooms: [A, B]}
)")
                .find("share no wall"),
            std::string::npos);
  std::string yaml = kTwoRooms;
  yaml.replace(yaml.find("[A, B]"), 6, "[A, Q]");
  EXPECT_NE(errorOf(yaml).find("no room named 'Q'"), std::string::npos);
}

TEST(Scene, WrongTypesAndBadYamlAreNamed) {
  EXPECT_NE(errorOf("seed: many\nfloors: [{height: 3, generate: {}}]\n").find("seed: 'many' is not a valid"),
            std::string::npos);
  EXPECT_NE(errorOf("floors: [{height: 3, generate: {rooms: [1]}}]\n").find("expected a list of 2 values"),
            std::string::npos);
  EXPECT_NE(errorOf("floors: [\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf("name: x\n").find("floors: needs a list"), std::string::npos);
}

// Found by the scene fuzzer (fuzz/): a list or a mapping where a key belongs escaped as yaml-cpp's conversion error.
TEST(Scene, KeysThatAreListsOrMappingsAreNamed) {
  EXPECT_NE(errorOf("floors:\n  - height: 3.0\n    generate: {length: 34, [3.5, 9], rooms: [4, 4]}\n")
                .find("bad.yaml:3: floors[0].generate: a key must be a single word"),
            std::string::npos)
      << errorOf("floors:\n  - height: 3.0\n    generate: {length: 34, [3.5, 9], rooms: [4, 4]}\n");
  EXPECT_NE(errorOf("{name: x}: 1\nfloors: [{height: 3, generate: {}}]\n").find("a key must be a single word"),
            std::string::npos);
}

}  // namespace strata::sim
