// Scene files: the built-in ones parse and build; bad files name the key and the problem.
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

}  // namespace strata::sim
