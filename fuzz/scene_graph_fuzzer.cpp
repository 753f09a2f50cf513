// libFuzzer target: scene-graph JSON (io/scene_graph_json.h); what it accepts must also save again, and draw in
// the viewer (io/scene_graph_viewer.h: the view of any map that loads).
#include <string>

#include "strata/core/errors.h"
#include "strata/io/scene_graph_json.h"
#include "strata/io/scene_graph_viewer.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const strata::SceneGraph scene =
        strata::sceneGraphFromJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    strata::sceneGraphToJson(scene);
    strata::sceneGraphViewJson(scene);
  } catch (const strata::Error&) {
  }
  return 0;
}
