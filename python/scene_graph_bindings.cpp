// strata.Key, strata.Layer, strata.SceneGraph (every query of graph/scene_graph.h), loading and saving.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings.h"
#include "strata/core/errors.h"
#include "strata/graph/scene_graph.h"
#include "strata/io/scene_graph_dot.h"
#include "strata/io/scene_graph_json.h"
#include "strata/io/scene_graph_viewer.h"

namespace py = pybind11;

namespace strata::python {
namespace {

const char* layerName(Layer layer) {
  switch (layer) {
    case Layer::Pose: return "pose";
    case Layer::Landmark: return "landmark";
    case Layer::Plane: return "plane";
    case Layer::Object: return "object";
    case Layer::Room: return "room";
    case Layer::Floor: return "floor";
    case Layer::Building: return "building";
  }
  return "?";
}

// A point given as any sequence of three numbers (a list, a tuple, a numpy array).
Vector3 point3(const py::object& p) {
  const auto v = p.cast<std::vector<double>>();
  if (v.size() != 3) throw InvalidArgument("a point has 3 coordinates, not " + std::to_string(v.size()));
  return Vector3(v[0], v[1], v[2]);
}

py::array_t<double> matrixOf(const std::vector<Vector2>& points) {
  py::array_t<double> out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    a(i, 0) = points[i].x();
    a(i, 1) = points[i].y();
  }
  return out;
}

py::object boxOf(const AlignedBox3& box) {
  if (box.isEmpty()) return py::none();
  py::array_t<double> out({py::ssize_t{2}, py::ssize_t{3}});
  auto a = out.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i) {
    a(0, i) = box.min()[i];
    a(1, i) = box.max()[i];
  }
  return std::move(out);
}

// A node's place in the hierarchy and its layer's attributes, as a dict.
py::dict nodeDict(const SceneGraph& g, Key key) {
  const SceneNode& n = g.node(key);
  py::dict d;
  d["key"] = key;
  d["layer"] = key.layer();
  d["kind"] = describe(n);
  d["parent"] = n.parent ? py::cast(*n.parent) : py::none();
  d["children"] = n.children;
  if (const auto* room = n.find<RoomNode>()) {
    d["room_kind"] = toString(room->kind);
    py::dict use;
    for (std::size_t u = 0; u < kRoomUses; ++u) use[toString(static_cast<RoomUse>(u))] = room->use[u];
    d["use"] = use;
    std::vector<std::pair<Key, Key>> pairs = room->walls.pairs;
    d["wall_pairs"] = pairs;
  } else if (const auto* plane = n.find<PlaneNode>()) {
    d["plane_kind"] = toString(plane->kind);
    d["extent"] = boxOf(plane->extent);
  } else if (const auto* object = n.find<ObjectNode>()) {
    d["class_name"] = object->class_name;
    d["box"] = boxOf(object->box);
  }
  return d;
}

std::vector<std::optional<Key>> roomsAt(const SceneGraph& g, const py::array_t<double>& points, double tolerance) {
  if (points.ndim() != 2 || points.shape(1) != 3) throw InvalidArgument("points must be an N x 3 array");
  const auto a = points.unchecked<2>();
  std::vector<Vector3> p;
  p.reserve(a.shape(0));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) p.emplace_back(a(i, 0), a(i, 1), a(i, 2));
  return g.roomsAt(p, tolerance);
}

void bindKey(py::module_& m) {
  py::enum_<Layer>(m, "Layer", "The layers of the scene graph")
      .value("POSE", Layer::Pose)
      .value("LANDMARK", Layer::Landmark)
      .value("PLANE", Layer::Plane)
      .value("OBJECT", Layer::Object)
      .value("ROOM", Layer::Room)
      .value("FLOOR", Layer::Floor)
      .value("BUILDING", Layer::Building);
  py::class_<Key>(m, "Key", "A node's name: a layer and an index, written 'x12', 'p3', 'r1'")
      .def(py::init([](const std::string& text) { return Key::parse(text); }), py::arg("text"))
      .def(py::init([](Layer layer, std::uint64_t index) { return Key(layer, index); }), py::arg("layer"),
           py::arg("index"))
      .def_property_readonly("layer", &Key::layer)
      .def_property_readonly("layer_name", [](Key k) { return layerName(k.layer()); })
      .def_property_readonly("index", &Key::index)
      .def("__str__", &Key::toString)
      .def("__repr__", [](Key k) { return "Key('" + k.toString() + "')"; })
      .def("__eq__", [](Key a, Key b) { return a == b; })
      .def("__eq__", [](Key a, const std::string& b) { return a.toString() == b; })
      .def("__lt__", [](Key a, Key b) { return a < b; })
      // Equal to its text, so hashed as its text: {Key('r1'): ...}['r1'] finds it.
      .def("__hash__", [](Key k) { return py::hash(py::str(k.toString())); });
  py::implicitly_convertible<py::str, Key>();
}

void bindQueries(py::class_<SceneGraph>& c) {
  c.def(
       "room_at",
       [](const SceneGraph& g, const py::object& p, double tolerance) { return g.roomAt(point3(p), tolerance); },
       py::arg("point"), py::arg("tolerance") = 0.0, "The room whose footprint holds the point (x-y), or None")
      .def("rooms_at", &roomsAt, py::arg("points"), py::arg("tolerance") = 0.0,
           "room_at for each row of an N x 3 array")
      .def("floor_of", &SceneGraph::floorOf, py::arg("key"), "The floor a node is on, or None")
      .def("objects_in", &SceneGraph::objectsIn, py::arg("room"), py::arg("class_name") = "",
           "The objects in a room, of one class when given")
      .def(
          "nearest",
          [](const SceneGraph& g, Layer layer, const py::object& p, std::size_t k) {
            return g.nearest(layer, point3(p), k);
          },
          py::arg("layer"), py::arg("point"), py::arg("k") = 1, "The k nodes of a layer nearest a point")
      .def("adjacent_rooms", &SceneGraph::adjacentRooms, py::arg("room"), py::arg("wall_gap") = 0.5,
           py::arg("min_shared") = 0.5, "Rooms that share a wall with this one")
      .def("path", &SceneGraph::path, py::arg("a"), py::arg("b"), "Rooms from a to b through doors (empty: none)")
      .def(
          "find_footprint",
          [](const SceneGraph& g, Key room) -> py::object {
            const auto f = g.findFootprint(room);
            return f ? py::object(matrixOf(*f)) : py::none();
          },
          py::arg("room"), "A room's footprint (N x 2, counter-clockwise), or None when its walls cut out none")
      .def(
          "footprint", [](const SceneGraph& g, Key room) { return matrixOf(g.footprint(room)); }, py::arg("room"),
          "A room's footprint (N x 2); raises when there is none")
      .def("area", &SceneGraph::area, py::arg("room"), "A room's footprint area [m^2]")
      .def(
          "bounding_box", [](const SceneGraph& g, Key key) { return boxOf(g.boundingBox(key)); }, py::arg("key"),
          "A node's box as [[min], [max]] (2 x 3), or None when it has none")
      .def("position", &SceneGraph::position, py::arg("key"), "A node's position (its variable, else its box centre)");
}

}  // namespace

void bindSceneGraph(py::module_& m) {
  bindKey(m);
  py::class_<SceneGraph> c(m, "SceneGraph", "The map: the factor graph with the hierarchy over its variables");
  c.def(py::init<>())
      .def("__len__", &SceneGraph::nodeCount)
      .def("node_count", &SceneGraph::nodeCount)
      .def("__contains__", &SceneGraph::hasNode)
      .def("has_node", &SceneGraph::hasNode, py::arg("key"))
      .def(
          "nodes",
          [](const SceneGraph& g, std::optional<Layer> layer) {
            if (layer) return g.nodes(*layer);
            std::vector<Key> all;
            for (Layer l : {Layer::Building, Layer::Floor, Layer::Room, Layer::Plane, Layer::Object, Layer::Pose,
                            Layer::Landmark}) {
              const std::vector<Key> keys = g.nodes(l);
              all.insert(all.end(), keys.begin(), keys.end());
            }
            return all;
          },
          py::arg("layer") = py::none(), "The nodes of a layer (all nodes when none is given)")
      .def("node", &nodeDict, py::arg("key"), "A node's attributes as a dict; raises when there is no such node")
      .def(
          "find_node",
          [](const SceneGraph& g, Key key) -> py::object {
            return g.hasNode(key) ? py::object(nodeDict(g, key)) : py::none();
          },
          py::arg("key"), "A node's attributes as a dict, or None when there is no such node")
      .def("parent", &SceneGraph::parent, py::arg("key"))
      .def("children", &SceneGraph::children, py::arg("key"))
      .def_property_readonly("doors",
                             [](const SceneGraph& g) {
                               py::list out;
                               for (const Door& d : g.doors()) {
                                 py::dict door;
                                 door["a"] = d.a;
                                 door["b"] = d.b;
                                 door["position"] = d.position;
                                 out.append(door);
                               }
                               return out;
                             })
      .def("to_json", &sceneGraphToJson, "The lossless JSON (docs/formats.md)")
      .def("save", &saveSceneGraph, py::arg("path"), "Saves the lossless JSON atomically")
      .def(
          "write_dot", [](const SceneGraph& g, const std::string& path) { writeSceneGraphDot(path, g); },
          py::arg("path"))
      .def(
          "write_viewer",
          [](const SceneGraph& g, const std::string& path, const std::string& title) {
            writeSceneGraphViewer(path, g, title);
          },
          py::arg("path"), py::arg("title") = "scene graph", "Writes the 3-D viewer page (strata view)");
  bindQueries(c);
  m.def("load_scene_graph", &loadSceneGraph, py::arg("path"), "Loads a scene graph saved as JSON");
  m.def("scene_graph_from_json", &sceneGraphFromJson, py::arg("text"), py::arg("source") = "<string>");
  m.def("save_scene_graph", &saveSceneGraph, py::arg("graph"), py::arg("path"));
}

}  // namespace strata::python
