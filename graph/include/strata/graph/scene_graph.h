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

#include <Eigen/Geometry>

#include "strata/graph/factor_graph.h"

namespace strata {

using AlignedBox3 = Eigen::AlignedBox<double, 3>;

inline Key B(std::uint64_t i) { return Key(Layer::Building, i); }

// How a room's footprint follows its walls: the rectangle cut out by two pairs of opposite walls, or for a corridor
// (one pair) the strip between them from `along_min` to `along_max` along the first wall's direction
// u = (-n_y, n_x) of its normal n, measured as u . p.
struct RoomWalls {
  std::vector<std::pair<Key, Key>> pairs;
  double along_min = 0, along_max = 0;  // corridors only
};

struct SceneNode {
  Key key = B(0);
  std::string label;                  // "keyframe", "wall", "room", "corridor", "floor", "building", an object class
  std::optional<Key> parent;
  std::vector<Key> children;          // in the order they were attached
  AlignedBox3 box;                    // world-frame extent as observed (planes, objects); empty when not known
  RoomWalls walls;                    // rooms only
};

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
  // Adds a node under `parent` (which must exist); the key must be new.
  void addNode(Key key, const std::string& label, std::optional<Key> parent = std::nullopt);
  // Moves a node under another parent (or to the top); a node cannot become its own ancestor.
  void setParent(Key key, std::optional<Key> parent);
  // Removes a node without children (and its doors); its variable, if any, stays in graph().
  void removeNode(Key key);
  void setLabel(Key key, const std::string& label);
  void setBox(Key key, const AlignedBox3& box);
  // Rooms: the walls (plane nodes with Plane3 variables) whose current values give the footprint.
  void setRoomWalls(Key room, const RoomWalls& walls);
  void addDoor(const Door& door);  // both rooms must exist and differ
  void clearDoors() { doors_.clear(); }

  bool hasNode(Key key) const;
  const SceneNode& node(Key key) const;
  const std::vector<Door>& doors() const { return doors_; }
  std::size_t nodeCount() const { return nodes_.size(); }

  // --- queries ---
  // Nodes of a layer, in key order.
  std::vector<Key> nodes(Layer layer) const;
  std::optional<Key> parent(Key key) const;
  std::vector<Key> children(Key key) const;
  // The room whose footprint contains p's x-y and whose height range (floor to ceiling) contains p's z; with
  // several (overlapping detections), the smallest.
  std::optional<Key> roomAt(const Vector3& p) const;
  // roomAt for many points at once (each footprint computed once).
  std::vector<std::optional<Key>> roomsAt(const std::vector<Vector3>& points) const;
  // The floor above key in the hierarchy (key itself for a floor).
  std::optional<Key> floorOf(Key key) const;
  // Objects under a room, all of them or those whose label is `label`.
  std::vector<Key> objectsIn(Key room, const std::string& label = "") const;
  // The k nodes of the layer nearest to p (by position(), ties by key), nearest first.
  std::vector<Key> nearest(Layer layer, const Vector3& p, std::size_t k) const;
  // Rooms connected to this one by a door (a stairwell's door may lead to another floor), or sharing a wall: on
  // the same floor, their footprints face each other across a gap of at most wall_gap along at least min_shared
  // metres. In key order.
  std::vector<Key> adjacentRooms(Key room, double wall_gap = 0.5, double min_shared = 0.5) const;
  // The shortest sequence of rooms from a to b (both included) stepping through doors; empty when b cannot be
  // reached.
  std::vector<Key> path(Key a, Key b) const;
  // Counter-clockwise corners in the world x-y plane from the room's current walls; throws when key is no room or
  // its walls do not cut out a polygon (parallel walls chosen as a pair of pairs).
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

  FactorGraph graph_;
  std::map<Key, SceneNode> nodes_;
  std::vector<Door> doors_;
};

}  // namespace strata
