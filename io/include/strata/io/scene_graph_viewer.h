// The scene-graph viewer: one self-contained HTML page (three.js and the viewer's script inlined, nothing fetched
// when it is opened, so it works from a file:// URL with no network) that draws a SceneGraph in 3-D the way the
// field draws one - floors stacked with a gap that a slider sets, rooms as coloured footprints, walls as planes,
// objects as labelled boxes by class, keyframes, the trajectory and loop closures, and the hierarchy's edges
// (building -> floors -> rooms -> objects) - each layer switchable, with orbit, pan and zoom, and a node's
// attributes shown on hover or click. When the ground truth is known, a switch overlays it.
//
// The page checks itself: once drawn, its <body> carries data-ready="true" and the count of what it drew per layer
// (data-floors, data-rooms, data-walls, data-objects, data-keyframes, data-loops, data-truth-rooms,
// data-truth-objects), so a headless browser can compare them with the map (docs/viewer.md).
#pragma once

#include <string>
#include <vector>

#include "strata/core/types.h"
#include "strata/graph/scene_graph.h"

namespace strata {

// What the viewer overlays from the ground truth: rooms (footprints at their floor's elevation), objects (boxes
// turned by yaw about z) and the true trajectory. World frame, as the map.
struct ViewerTruth {
  struct Room {
    std::string name, kind;          // kind: "room", "corridor", "stairs"
    double elevation = 0;            // where the footprint is drawn
    std::vector<Vector2> footprint;  // counter-clockwise
  };
  struct Object {
    std::string class_name;
    Vector3 center = Vector3::Zero(), size = Vector3::Zero();
    double yaw = 0;
  };
  std::vector<Room> rooms;
  std::vector<Object> objects;
  std::vector<Vector3> trajectory;
};

// What the page draws, layer by layer, as the JSON it embeds (its schema: docs/viewer.md). A loop closure is a
// between factor of the graph that joins two keyframes that are not consecutive.
std::string sceneGraphViewJson(const SceneGraph& scene, const ViewerTruth* truth = nullptr);

// The whole page. `title` names it in the browser's tab and its heading.
std::string sceneGraphViewerPage(const SceneGraph& scene, const std::string& title, const ViewerTruth* truth = nullptr);
// Writes the page atomically; throws IoError.
void writeSceneGraphViewer(const std::string& path, const SceneGraph& scene, const std::string& title,
                           const ViewerTruth* truth = nullptr);

}  // namespace strata
