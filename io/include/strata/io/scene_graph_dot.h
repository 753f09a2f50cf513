// The scene graph as a Graphviz DOT file: the hierarchy (building, floors, rooms, planes, objects) as a tree, doors
// as dashed edges between rooms. Keyframes are summarized per parent ("x: 120 keyframes") so that a building-sized
// map stays readable; factors are not drawn (the hierarchy is what a reader looks for).
#pragma once

#include <iosfwd>
#include <string>

#include "strata/graph/scene_graph.h"

namespace strata {

void writeSceneGraphDot(std::ostream& out, const SceneGraph& scene);
void writeSceneGraphDot(const std::string& path, const SceneGraph& scene);  // atomic; throws IoError

}  // namespace strata
