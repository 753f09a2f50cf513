// The built-in scenes, as scene YAML (the same text users can start from: `strata simulate NAME --print-scene`).
#include <map>

#include "strata/core/errors.h"
#include "strata/sim/scene.h"

namespace strata::sim {
namespace {

const char* kSmall = R"(# small: one floor, a corridor and four rooms; for unit tests.
name: small
seed: 1
floors:
  - height: 3.0
    generate: {length: 12, corridor_width: 2.0, depth: [4.5, 4.5], rooms: [2, 2], room_width: [4, 8], inner_doors: 0.5}
trajectory: {revisits: 2}
)";

const char* kOffice =
    R"(# office: two floors of eight rooms each along a corridor, stairs between them, yawed 20 degrees.
name: office
seed: 7
building: {yaw_deg: 20}
floors:
  - height: 3.0
    generate: {length: 34, corridor_width: 2.2, depth: [5.5, 5.0], rooms: [4, 4], room_width: [3.5, 9], inner_doors: 0.3}
  - height: 3.0
    generate: {length: 34, corridor_width: 2.2, depth: [5.5, 5.0], rooms: [4, 4], room_width: [3.5, 9], inner_doors: 0.3}
trajectory: {revisits: 2}
)";

const char* kTower = R"(# tower: five floors of twelve rooms each, stairs between them.
name: tower
seed: 11
building: {yaw_deg: -35}
floors:
  - &floor
    height: 3.2
    generate: {length: 40, corridor_width: 2.4, depth: [5.0, 5.0], rooms: [6, 6], room_width: [3.0, 7], inner_doors: 0.25}
  - *floor
  - *floor
  - *floor
  - *floor
trajectory: {revisits: 1, keyframe_distance: 1.2, keyframe_angle_deg: 40}
)";

// dynamic: the office, with people walking its corridors.
std::string dynamicScene() {
  std::string yaml = kOffice;
  const std::string from = "name: office";
  yaml.replace(yaml.find(from), from.size(), "name: dynamic");
  yaml.replace(0, yaml.find('\n'), "# dynamic: the office with six people walking its corridors.");
  return yaml + "people: {count: 6, speed: 1.0}\n";
}

const std::map<std::string, std::string>& scenes() {
  static const std::map<std::string, std::string> s{
      {"small", kSmall}, {"office", kOffice}, {"tower", kTower}, {"dynamic", dynamicScene()}};
  return s;
}

}  // namespace

std::vector<std::string> builtinSceneNames() { return {"small", "office", "tower", "dynamic"}; }

bool isBuiltinScene(const std::string& name) { return scenes().count(name) > 0; }

std::string builtinSceneYaml(const std::string& name) {
  const auto it = scenes().find(name);
  if (it == scenes().end()) throw InvalidArgument("no built-in scene '" + name + "' (small, office, tower, dynamic)");
  return it->second;
}

SceneDescription sceneByNameOrPath(const std::string& name_or_path) {
  if (isBuiltinScene(name_or_path)) return parseScene(builtinSceneYaml(name_or_path), name_or_path + " (built-in)");
  return loadScene(name_or_path);
}

}  // namespace strata::sim
