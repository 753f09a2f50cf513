// The nodes of a SceneGraph: where a node sits in the hierarchy, and the typed attributes of its layer (a room's
// kind and walls, a plane's kind and observed extent, an object's class and box).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Geometry>

#include "strata/core/key.h"
#include "strata/core/types.h"

namespace strata {

using AlignedBox3 = Eigen::AlignedBox<double, 3>;

inline Key B(std::uint64_t i) { return Key(Layer::Building, i); }

// Wall: a wall of a room or corridor. Horizontal: a floor or ceiling. Other: furniture, stair steps, and planes not
// classified yet.
enum class PlaneKind { Wall, Horizontal, Other };
const char* toString(PlaneKind kind);  // "wall", "horizontal", "other"
std::optional<PlaneKind> planeKindNamed(const std::string& name);

// A room proper (four walls), a corridor (two facing walls), or a stairwell (a room or corridor the robot climbed
// in).
enum class RoomKind { Room, Corridor, Stairwell };
const char* toString(RoomKind kind);  // "room", "corridor", "stairwell"
std::optional<RoomKind> roomKindNamed(const std::string& name);

// What a room is used for: inferred from the objects in it and its kind (mapping/room_use.h).
enum class RoomUse { Office, Meeting, Lounge, Bedroom, Storage, Corridor, Stairwell };
constexpr std::size_t kRoomUses = 7;
const char* toString(RoomUse use);  // "office", "meeting", "lounge", "bedroom", "storage", "corridor", "stairwell"
std::optional<RoomUse> roomUseNamed(const std::string& name);
// A probability per use, in RoomUse order; all zero when not inferred.
using RoomUseProbabilities = std::array<double, kRoomUses>;

// How a room's footprint follows its walls: the rectangle cut out by two pairs of opposite walls, or for a corridor
// (one pair) the strip between them from `along_min` to `along_max` along the first wall's direction
// u = (-n_y, n_x) of its normal n, measured as u . p.
struct RoomWalls {
  std::vector<std::pair<Key, Key>> pairs;
  double along_min = 0, along_max = 0;  // corridors only
};

// One attribute type per layer. The geometry that the factor graph estimates (a keyframe's pose, a plane, a room's
// centre) lives there, not here; these hold what the graph does not: kinds, extents as observed, walls, classes.
struct BuildingNode {};
struct FloorNode {};
struct RoomNode {
  RoomKind kind = RoomKind::Room;
  RoomWalls walls;  // empty until set: then the footprint follows the walls' current values
  // A room of any other shape (found from free space): its footprint's corners relative to its centre (x-y),
  // counter-clockwise, so that the footprint moves with the centre. Used when `walls` is empty.
  std::vector<Vector2> outline;
  std::vector<Key> outline_walls;  // the walls along the outline: its height range (plane variables of the graph)
  RoomUseProbabilities use{};
};
struct PlaneNode {
  PlaneKind kind = PlaneKind::Other;
  AlignedBox3 extent;  // world frame, of its observed patches; empty when not known
};
struct ObjectNode {
  std::string class_name;  // the detector's class ("chair")
  AlignedBox3 box;         // world frame; empty when not known
};
struct LandmarkNode {};
struct KeyframeNode {};

using NodeAttributes =
    std::variant<BuildingNode, FloorNode, RoomNode, PlaneNode, ObjectNode, LandmarkNode, KeyframeNode>;

// The attributes a node of this layer starts with (a BuildingNode for a building key, ...).
NodeAttributes defaultAttributes(Layer layer);
// Whether the attributes are of the type the layer's nodes carry.
bool attributesFit(Layer layer, const NodeAttributes& attributes);

struct SceneNode {
  Key key = B(0);
  std::optional<Key> parent;
  std::vector<Key> children;  // in the order they were attached
  NodeAttributes attributes;

  // The attributes as T, or null when the node is of another kind.
  template <class T>
  const T* find() const {
    return std::get_if<T>(&attributes);
  }
};

// What a node is, in a word or two: "keyframe", "wall", "corridor", an object's class. For drawings and DOT files.
std::string describe(const SceneNode& node);

}  // namespace strata
