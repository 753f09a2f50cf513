// Save a map as JSON, load it back and check it is the same map; also write a DOT drawing of its hierarchy
// (render it with `dot -Tsvg small.dot -o small.svg`).
#include <cstdio>
#include <filesystem>

#include "map_builtin_scene.h"
#include "strata/io/scene_graph_dot.h"
#include "strata/io/scene_graph_json.h"

int main() {
  using namespace strata;
  const auto mapper = examples::mapBuiltinScene("small");
  const SceneGraph& map = mapper->scene();
  const std::string dir = (std::filesystem::temp_directory_path() / "strata_example").string();
  std::filesystem::create_directories(dir);
  saveSceneGraph(map, dir + "/small.json");
  writeSceneGraphDot(dir + "/small.dot", map);

  const SceneGraph loaded = loadSceneGraph(dir + "/small.json");
  const bool same_text = sceneGraphToJson(loaded) == sceneGraphToJson(map);
  const bool same_cost = loaded.graph().objective() == map.graph().objective();
  const Vector3 probe = mapper->pose(0).translation();
  const bool same_answer = loaded.roomAt(probe) == map.roomAt(probe);
  std::printf("saved %zu nodes, %zu variables, %zu factors to %s/small.json\n", map.nodeCount(),
              map.graph().variableCount(), map.graph().factorCount(), dir.c_str());
  std::printf("reloaded: same file %s, same objective %s, same room at the start %s\n", same_text ? "yes" : "NO",
              same_cost ? "yes" : "NO", same_answer ? "yes" : "NO");
  return same_text && same_cost && same_answer ? 0 : 1;
}
