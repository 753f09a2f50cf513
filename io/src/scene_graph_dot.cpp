#include "strata/io/scene_graph_dot.h"

#include <ostream>

#include "strata/core/atomic_file.h"

namespace strata {
namespace {

const char* shapeOf(Layer layer) {
  switch (layer) {
    case Layer::Building: return "house";
    case Layer::Floor: return "box";
    case Layer::Room: return "ellipse";
    case Layer::Plane: return "parallelogram";
    case Layer::Object: return "diamond";
    default: break;
  }
  return "point";
}

// A label is shown in quotes: escape what DOT would read as syntax.
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void writeNode(std::ostream& out, const SceneGraph& scene, Key key) {
  const SceneNode& n = scene.node(key);
  std::string label = key.toString() + "\\n" + describe(n);
  const RoomNode* room = n.find<RoomNode>();
  if (room && !room->walls.pairs.empty()) {
    label += scene.findFootprint(key) ? "\\n" + std::to_string(static_cast<int>(scene.area(key) + 0.5)) + " m2"
                                      : "\\n(no footprint)";
  }
  out << "  " << quoted(key.toString()) << " [shape=" << shapeOf(key.layer()) << ", label=\"" << label << "\"];\n";
  std::size_t keyframes = 0;
  for (Key c : n.children) {
    if (c.layer() == Layer::Pose) {
      ++keyframes;
      continue;
    }
    out << "  " << quoted(key.toString()) << " -> " << quoted(c.toString()) << ";\n";
  }
  if (keyframes > 0) {
    const std::string summary = key.toString() + "_keyframes";
    out << "  " << quoted(summary) << " [shape=note, label=\"" << keyframes << " keyframes\"];\n";
    out << "  " << quoted(key.toString()) << " -> " << quoted(summary) << " [style=dotted];\n";
  }
}

}  // namespace

void writeSceneGraphDot(std::ostream& out, const SceneGraph& scene) {
  out << "digraph scene_graph {\n  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=10];\n";
  for (Layer layer : {Layer::Building, Layer::Floor, Layer::Room, Layer::Plane, Layer::Object, Layer::Landmark}) {
    for (Key k : scene.nodes(layer)) writeNode(out, scene, k);
  }
  for (Key k : scene.nodes(Layer::Pose)) {
    if (!scene.node(k).parent) writeNode(out, scene, k);  // a keyframe outside the hierarchy
  }
  for (const Door& d : scene.doors()) {
    out << "  " << quoted(d.a.toString()) << " -> " << quoted(d.b.toString())
        << " [style=dashed, dir=none, color=gray40, label=\"door\", constraint=false];\n";
  }
  out << "}\n";
}

void writeSceneGraphDot(const std::string& path, const SceneGraph& scene) {
  writeFileAtomically(path, [&](std::ostream& out) { writeSceneGraphDot(out, scene); });
}

}  // namespace strata
