// Saving and loading a whole SceneGraph as JSON, losslessly: every variable (type, value, constant flag), every
// factor (type, keys, measurement, information or sigmas, robust loss), every scene node (parent, children in
// order, and its layer's attributes: a plane's kind and extent, a room's kind and walls, an object's class and box)
// and every door. Doubles are written in their shortest round-trip form, so
// load(save(g)) has bit-identical values and factors that evaluate bit-identically. Schema: docs/formats.md
// ("Scene graph JSON"), format "strata-scene-graph", version 2 (version 1, with free-text node labels, is read too).
//
// The file lists one variable, factor, node or door per line, so messages can name the line of a bad entry.
#pragma once

#include <string>

#include "strata/graph/scene_graph.h"

namespace strata {

constexpr int kSceneGraphJsonVersion = 2;

std::string sceneGraphToJson(const SceneGraph& scene);
// Throws InvalidArgument when the graph holds a factor type the format does not know.
void saveSceneGraph(const SceneGraph& scene, const std::string& path);  // atomic; throws IoError

// Throws ParseError naming `source`, the line of the offending entry and the problem (bad JSON, another format or
// a newer version, an unknown variable or factor type, a missing field, a dangling key, a value of the wrong size).
SceneGraph sceneGraphFromJson(const std::string& text, const std::string& source);
SceneGraph loadSceneGraph(const std::string& path);  // throws IoError when the file cannot be read

}  // namespace strata
