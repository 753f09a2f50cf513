// SceneGraph: the factor graph seen as a map. One structure holds the estimated variables and factors (graph())
// and the hierarchy over them: building -> floors -> rooms -> planes and objects, and each keyframe under the room
// (or, outside every room, the floor) it is in. Queries read the current estimate, so after an optimization a
// room's footprint follows its optimized walls.
//
// Nodes are named by Key; the layer is the key's (x keyframe, p plane, o object, r room, f floor, b building).
// A node may or may not have a variable in graph(): keyframes, planes, rooms (their centre) and floors (their
// travel height) do, the building does not.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "strata/graph/factor_graph.h"
#include "strata/graph/scene_node.h"

namespace strata {

// A door: an opening the robot passed through from one room to the other.
struct Door {
  Key a = R(0), b = R(0);
  Vector3 position = Vector3::Zero();
};

class SceneGraph {
 public:
  FactorGraph& graph() { return graph_; }
  const FactorGraph& graph() const { return graph_; }

  // --- building the hierarchy (each throws InvalidArgument naming the key on a misuse) ---
  // Adds a node under `parent` (which must exist); the key must be new, and the attributes those of its layer (a
  // RoomNode for a room key, its walls as setAttributes() needs them). Without attributes, the layer's defaults.
  void addNode(Key key, NodeAttributes attributes, std::optional<Key> parent = std::nullopt);
  void addNode(Key key, std::optional<Key> parent = std::nullopt);
  // Moves a node under another parent (or to the top); a node cannot become its own ancestor.
  void setParent(Key key, std::optional<Key> parent);
  // Removes a node without children (and its doors); its variable, if any, stays in graph().
  void removeNode(Key key);
  // New attributes for a node, of its layer's type; a room's walls must be plane variables of graph() (one or two
  // pairs; a corridor's along_max > along_min).
  void setAttributes(Key key, NodeAttributes attributes);
  // A room's walls, its kind kept.
  void setRoomWalls(Key room, const RoomWalls& walls);
  void addDoor(const Door& door);  // both rooms must exist and differ
  void clearDoors() { doors_.clear(); }

  bool hasNode(Key key) const;
  // The node; node() throws InvalidArgument when there is none, findNode() gives null.
  const SceneNode& node(Key key) const;
  const SceneNode* findNode(Key key) const;
  // A node's typed attributes: find<RoomNode>(key) is null when there is no such node or it is no room; get<T>
  // throws InvalidArgument then.
  template <class T>
  const T* find(Key key) const {
    const SceneNode* n = findNode(key);
    return n ? n->find<T>() : nullptr;
  }
  template <class T>
  const T& get(Key key) const {
    const T* attributes = find<T>(key);
    if (!attributes) throwWrongKind(key);
    return *attributes;
  }
  const std::vector<Door>& doors() const { return doors_; }
  std::size_t nodeCount() const { return nodes_.size(); }

  // --- queries ---
  // Nodes of a layer, in key order.
  std::vector<Key> nodes(Layer layer) const;
  std::optional<Key> parent(Key key) const;
  std::vector<Key> children(Key key) const;
  // The room whose footprint contains p's x-y and whose height range (floor to ceiling) contains p's z; with
  // several (overlapping detections), the smallest. With a tolerance, a point in no footprint but within
  // `tolerance` [m] of some (an object against a wall, its centre on the wall's face) is in the nearest.
  std::optional<Key> roomAt(const Vector3& p, double tolerance = 0) const;
  // roomAt for many points at once (each footprint computed once).
  std::vector<std::optional<Key>> roomsAt(const std::vector<Vector3>& points, double tolerance = 0) const;
  // The floor above key in the hierarchy (key itself for a floor).
  std::optional<Key> floorOf(Key key) const;
  // Objects under a room, all of them or those of one class.
  std::vector<Key> objectsIn(Key room, const std::string& class_name = "") const;
  // The k nodes of the layer nearest to p (by position(), ties by key), nearest first.
  std::vector<Key> nearest(Layer layer, const Vector3& p, std::size_t k) const;
  // Rooms connected to this one by a door (a stairwell's door may lead to another floor), or sharing a wall: on
  // the same floor, their footprints face each other across a gap of at most wall_gap along at least min_shared
  // metres. In key order.
  std::vector<Key> adjacentRooms(Key room, double wall_gap = 0.5, double min_shared = 0.5) const;
  // The shortest sequence of rooms from a to b (both included) stepping through doors; empty when b cannot be
  // reached.
  std::vector<Key> path(Key a, Key b) const;
  // Counter-clockwise corners in the world x-y plane from the room's current walls; nothing when key is no room
  // with walls, or its walls do not cut out a simple polygon (parallel walls chosen as a pair of pairs, corridor
  // walls that are not parallel). footprint() throws InvalidArgument saying why instead.
  std::optional<std::vector<Vector2>> findFootprint(Key room) const;
  std::vector<Vector2> footprint(Key room) const;
  double area(Key room) const;  // of the footprint [m^2]
  // World-frame box: a room's footprint times its height range, a floor's or the building's children together,
  // a keyframe's position, a plane's or object's observed extent.
  AlignedBox3 boundingBox(Key key) const;
  // Where a node is: a keyframe's position, a room's centre, a plane's or object's box centre, a floor's or the
  // building's box centre.
  Vector3 position(Key key) const;

 private:
  SceneNode& mutableNode(Key key);
  [[noreturn]] void throwWrongKind(Key key) const;
  void checkAttributes(Key key, const NodeAttributes& attributes) const;  // throws InvalidArgument
  std::optional<std::vector<Vector2>> footprintOrWhy(Key room, std::string* why) const;

  FactorGraph graph_;
  std::map<Key, SceneNode> nodes_;
  std::vector<Door> doors_;
};

}  // namespace strata
