#include "strata/graph/scene_graph.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <set>

#include "room_footprint.h"
#include "strata/core/angles.h"
#include "strata/core/enum_names.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

std::string name(Key key) { return key.toString(); }

// Wall lines within this of parallel cut out no corner (their intersection is far off and ill-conditioned), and a
// corridor's two walls must be parallel to within it.
constexpr double kParallelToleranceDeg = 10;

// The line a vertical wall plane draws on the x-y plane, as n . p + d = 0 with a unit 2-D normal.
struct Line2 {
  Vector2 n;
  double d;
};

std::optional<Line2> wallLine(const Plane3& plane) {
  const Vector2 n = plane.normal().head<2>();
  const double norm = n.norm();
  if (norm < 0.5) return std::nullopt;  // not a wall: the normal is not horizontal
  return Line2{n / norm, plane.distance() / norm};
}

std::optional<Vector2> intersect(const Line2& a, const Line2& b) {
  Matrix2 A;
  A << a.n.transpose(), b.n.transpose();
  const double det = A.determinant();
  if (std::abs(det) < std::sin(deg2rad(kParallelToleranceDeg))) return std::nullopt;  // (nearly) parallel
  return A.inverse() * Vector2(-a.d, -b.d);
}

}  // namespace

namespace {

constexpr NameTable<PlaneKind, 3> kPlaneKindNames{
    {{PlaneKind::Wall, "wall"}, {PlaneKind::Horizontal, "horizontal"}, {PlaneKind::Other, "other"}}};
constexpr NameTable<RoomKind, 3> kRoomKindNames{
    {{RoomKind::Room, "room"}, {RoomKind::Corridor, "corridor"}, {RoomKind::Stairwell, "stairwell"}}};
constexpr NameTable<RoomUse, kRoomUses> kRoomUseNames{{{RoomUse::Office, "office"},
                                                       {RoomUse::Meeting, "meeting"},
                                                       {RoomUse::Lounge, "lounge"},
                                                       {RoomUse::Bedroom, "bedroom"},
                                                       {RoomUse::Storage, "storage"},
                                                       {RoomUse::Corridor, "corridor"},
                                                       {RoomUse::Stairwell, "stairwell"}}};

}  // namespace

const char* toString(PlaneKind kind) { return nameOf(kPlaneKindNames, kind); }
std::optional<PlaneKind> planeKindNamed(const std::string& name) { return valueNamed(kPlaneKindNames, name); }
const char* toString(RoomKind kind) { return nameOf(kRoomKindNames, kind); }
const char* toString(RoomUse use) { return nameOf(kRoomUseNames, use); }
std::optional<RoomUse> roomUseNamed(const std::string& name) { return valueNamed(kRoomUseNames, name); }
std::optional<RoomKind> roomKindNamed(const std::string& name) { return valueNamed(kRoomKindNames, name); }

NodeAttributes defaultAttributes(Layer layer) {
  switch (layer) {
    case Layer::Building: return BuildingNode{};
    case Layer::Floor: return FloorNode{};
    case Layer::Room: return RoomNode{};
    case Layer::Plane: return PlaneNode{};
    case Layer::Object: return ObjectNode{};
    case Layer::Landmark: return LandmarkNode{};
    case Layer::Pose: break;
  }
  return KeyframeNode{};
}

bool attributesFit(Layer layer, const NodeAttributes& attributes) {
  return defaultAttributes(layer).index() == attributes.index();
}

std::string describe(const SceneNode& node) {
  struct Describe {
    std::string operator()(const BuildingNode&) const { return "building"; }
    std::string operator()(const FloorNode&) const { return "floor"; }
    std::string operator()(const RoomNode& r) const { return toString(r.kind); }
    std::string operator()(const PlaneNode& p) const { return toString(p.kind); }
    std::string operator()(const ObjectNode& o) const { return o.class_name; }
    std::string operator()(const LandmarkNode&) const { return "landmark"; }
    std::string operator()(const KeyframeNode&) const { return "keyframe"; }
  };
  return std::visit(Describe{}, node.attributes);
}

void SceneGraph::addNode(Key key, NodeAttributes attributes, std::optional<Key> parent) {
  if (hasNode(key)) throw InvalidArgument("scene node " + name(key) + " already exists");
  if (parent && !hasNode(*parent))
    throw InvalidArgument("parent " + name(*parent) + " of " + name(key) + " does not exist");
  checkAttributes(key, attributes);
  SceneNode n;
  n.key = key;
  n.attributes = std::move(attributes);
  nodes_.emplace(key, std::move(n));
  if (parent) setParent(key, parent);
}

void SceneGraph::addNode(Key key, std::optional<Key> parent) { addNode(key, defaultAttributes(key.layer()), parent); }

SceneNode& SceneGraph::mutableNode(Key key) {
  const auto it = nodes_.find(key);
  if (it == nodes_.end()) throw InvalidArgument("no scene node " + name(key));
  return it->second;
}

const SceneNode& SceneGraph::node(Key key) const { return const_cast<SceneGraph*>(this)->mutableNode(key); }

const SceneNode* SceneGraph::findNode(Key key) const {
  const auto it = nodes_.find(key);
  return it == nodes_.end() ? nullptr : &it->second;
}

void SceneGraph::throwWrongKind(Key key) const {
  if (!hasNode(key)) throw InvalidArgument("no scene node " + name(key));
  throw InvalidArgument("scene node " + name(key) + " is a " + describe(node(key)) + ", not of the kind asked for");
}

bool SceneGraph::hasNode(Key key) const { return nodes_.count(key) > 0; }

void SceneGraph::setParent(Key key, std::optional<Key> parent) {
  SceneNode& n = mutableNode(key);
  if (parent) {
    for (std::optional<Key> a = parent; a; a = node(*a).parent) {
      if (*a == key) throw InvalidArgument("scene node " + name(key) + " cannot be its own ancestor");
    }
  }
  if (n.parent == parent) return;
  if (n.parent) {
    auto& siblings = mutableNode(*n.parent).children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), key));
  }
  n.parent = parent;
  if (parent) mutableNode(*parent).children.push_back(key);
}

void SceneGraph::removeNode(Key key) {
  if (!node(key).children.empty()) throw InvalidArgument("scene node " + name(key) + " still has children");
  setParent(key, std::nullopt);
  doors_.erase(std::remove_if(doors_.begin(), doors_.end(), [&](const Door& d) { return d.a == key || d.b == key; }),
               doors_.end());
  nodes_.erase(key);
}

void SceneGraph::setAttributes(Key key, NodeAttributes attributes) {
  SceneNode& n = mutableNode(key);
  checkAttributes(key, attributes);
  n.attributes = std::move(attributes);
}

void SceneGraph::checkAttributes(Key key, const NodeAttributes& attributes) const {
  if (!attributesFit(key.layer(), attributes)) {
    throw InvalidArgument("scene node " + name(key) + ": these attributes are not those of its layer");
  }
  if (const RoomNode* room = std::get_if<RoomNode>(&attributes); room && !room->walls.pairs.empty()) {
    const RoomWalls& walls = room->walls;
    if (walls.pairs.size() > 2) throw InvalidArgument("room " + name(key) + " needs one or two wall pairs");
    for (const auto& [a, b] : walls.pairs) {
      for (Key k : {a, b}) {
        if (!graph_.contains(k) || graph_.type(k) != VariableType::Plane3) {
          throw InvalidArgument("wall " + name(k) + " of room " + name(key) + " is not a plane of the graph");
        }
      }
    }
    if (walls.pairs.size() == 1 && !(walls.along_max > walls.along_min)) {
      throw InvalidArgument("corridor " + name(key) + " needs along_max > along_min");
    }
  }
  if (const RoomNode* room = std::get_if<RoomNode>(&attributes); room && !room->outline.empty()) {
    if (room->outline.size() < 3) throw InvalidArgument("room " + name(key) + ": an outline needs 3 corners or more");
    for (Key k : room->outline_walls) {
      if (!graph_.contains(k) || graph_.type(k) != VariableType::Plane3) {
        throw InvalidArgument("wall " + name(k) + " of room " + name(key) + " is not a plane of the graph");
      }
    }
    for (const Vector2& c : room->outline) {
      if (!c.allFinite()) throw InvalidArgument("room " + name(key) + ": an outline corner is not finite");
    }
  }
}

void SceneGraph::setRoomWalls(Key room, const RoomWalls& walls) {
  RoomNode r = get<RoomNode>(room);
  if (walls.pairs.empty()) throw InvalidArgument("room " + name(room) + " needs one or two wall pairs");
  r.walls = walls;
  r.outline.clear();
  setAttributes(room, r);
}

void SceneGraph::addDoor(const Door& door) {
  if (!hasNode(door.a) || !hasNode(door.b)) throw InvalidArgument("a door needs two existing rooms");
  if (door.a == door.b) throw InvalidArgument("a door joins two different rooms, got " + name(door.a) + " twice");
  doors_.push_back(door);
}

std::vector<Key> SceneGraph::nodes(Layer layer) const {
  std::vector<Key> out;
  for (const auto& [key, n] : nodes_) {
    if (key.layer() == layer) out.push_back(key);
  }
  return out;
}

std::optional<Key> SceneGraph::parent(Key key) const { return node(key).parent; }

std::vector<Key> SceneGraph::children(Key key) const { return node(key).children; }

std::optional<Key> SceneGraph::floorOf(Key key) const {
  for (std::optional<Key> a = key; a; a = node(*a).parent) {
    if (a->layer() == Layer::Floor) return a;
  }
  return std::nullopt;
}

std::vector<Key> SceneGraph::objectsIn(Key room, const std::string& class_name) const {
  std::vector<Key> out;
  for (Key c : node(room).children) {
    const ObjectNode* object = find<ObjectNode>(c);
    if (object && (class_name.empty() || object->class_name == class_name)) out.push_back(c);
  }
  return out;
}

namespace {

// The corners of the strip between a corridor's walls a and b from along_min to along_max.
std::optional<std::vector<Vector2>> corridorCorners(const Line2& a, const Line2& b, const RoomWalls& walls,
                                                    std::string* why) {
  const Vector2 u(-a.n.y(), a.n.x());
  std::vector<Vector2> corners;
  for (const Line2& l : {a, b}) {
    if (std::abs(l.n.dot(u)) > std::sin(deg2rad(kParallelToleranceDeg))) {
      *why = "its walls are not parallel";
      return std::nullopt;
    }
    for (double s : {walls.along_min, walls.along_max}) {
      // The point of the line at u . p = s.
      Matrix2 A;
      A << l.n.transpose(), u.transpose();
      corners.push_back(A.inverse() * Vector2(-l.d, s));
    }
  }
  std::swap(corners[2], corners[3]);  // a(min), a(max), b(max), b(min): around the strip
  return corners;
}

// The corners of the rectangle two pairs of opposite walls cut out.
std::optional<std::vector<Vector2>> roomCorners(const Line2& a0, const Line2& b0, const Line2& a1, const Line2& b1,
                                                std::string* why) {
  std::vector<Vector2> corners;
  for (const auto& [p, q] : {std::pair{a0, a1}, {a1, b0}, {b0, b1}, {b1, a0}}) {
    const auto c = intersect(p, q);
    if (!c) {
      *why = "its wall pairs are parallel to each other";
      return std::nullopt;
    }
    corners.push_back(*c);
  }
  return corners;
}

}  // namespace

std::optional<std::vector<Vector2>> SceneGraph::footprintOrWhy(Key room, std::string* why) const {
  const RoomNode* r = find<RoomNode>(room);
  if (!r || (r->walls.pairs.empty() && r->outline.empty())) {
    *why = "is not a room with walls or an outline";
    return std::nullopt;
  }
  if (r->walls.pairs.empty()) {  // any shape, carried by its centre
    if (!graph_.contains(room)) {
      *why = "has an outline but no centre";
      return std::nullopt;
    }
    const Vector2 centre = graph_.point3(room).head<2>();
    std::vector<Vector2> corners;
    for (const Vector2& c : r->outline) corners.push_back(centre + c);
    return detail::counterClockwiseSimplePolygon(corners, why);
  }
  std::vector<Line2> lines;
  for (const auto& [a, b] : r->walls.pairs) {
    for (Key k : {a, b}) {
      const std::optional<Line2> line = wallLine(graph_.plane3(k));
      if (!line) {
        *why = "its wall " + name(k) + " is not vertical";
        return std::nullopt;
      }
      lines.push_back(*line);
    }
  }
  const std::optional<std::vector<Vector2>> corners = lines.size() == 2
                                                          ? corridorCorners(lines[0], lines[1], r->walls, why)
                                                          : roomCorners(lines[0], lines[1], lines[2], lines[3], why);
  if (!corners) return std::nullopt;
  return detail::counterClockwiseSimplePolygon(*corners, why);
}

std::optional<std::vector<Vector2>> SceneGraph::findFootprint(Key room) const {
  std::string why;
  return footprintOrWhy(room, &why);
}

std::vector<Vector2> SceneGraph::footprint(Key room) const {
  const RoomNode* r = find<RoomNode>(room);
  if (!r || (r->walls.pairs.empty() && r->outline.empty())) {
    throw InvalidArgument(name(room) + " is not a room with walls or an outline");
  }
  std::string why;
  std::optional<std::vector<Vector2>> polygon = footprintOrWhy(room, &why);
  if (!polygon) throw InvalidArgument(describe(node(room)) + " " + name(room) + ": " + why);
  return std::move(*polygon);
}

double SceneGraph::area(Key room) const { return detail::polygonArea(footprint(room)); }

AlignedBox3 SceneGraph::boundingBox(Key key) const {
  const SceneNode& n = node(key);
  AlignedBox3 box;
  switch (key.layer()) {
    case Layer::Pose:
      if (graph_.contains(key)) box.extend(graph_.pose3(key).translation());
      return box;
    case Layer::Room: {
      const RoomNode& room = get<RoomNode>(key);
      if (room.walls.pairs.empty() && room.outline.empty()) return box;
      // The height range of its walls: the pairs, or for a room of any shape the walls along its outline.
      std::vector<Key> walls;
      for (const auto& [a, b] : room.walls.pairs) walls.insert(walls.end(), {a, b});
      walls.insert(walls.end(), room.outline_walls.begin(), room.outline_walls.end());
      double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
      for (Key w : walls) {
        const PlaneNode* wall = find<PlaneNode>(w);
        if (!wall || wall->extent.isEmpty()) continue;
        z_lo = std::min(z_lo, wall->extent.min().z());
        z_hi = std::max(z_hi, wall->extent.max().z());
      }
      if (z_lo > z_hi && graph_.contains(key)) z_lo = z_hi = graph_.point3(key).z();
      for (const Vector2& c : footprint(key)) {
        box.extend(Vector3(c.x(), c.y(), z_lo));
        box.extend(Vector3(c.x(), c.y(), z_hi));
      }
      return box;
    }
    case Layer::Floor:
    case Layer::Building:
      for (Key c : n.children) {
        if (c.layer() == Layer::Pose) continue;  // the rooms, planes and floors make the extent
        box.extend(boundingBox(c));
      }
      return box;
    case Layer::Plane: return get<PlaneNode>(key).extent;
    case Layer::Object: return get<ObjectNode>(key).box;
    case Layer::Landmark: break;
  }
  return box;
}

Vector3 SceneGraph::position(Key key) const {
  if (graph_.contains(key)) {
    switch (graph_.type(key)) {
      case VariableType::Pose3: return graph_.pose3(key).translation();
      case VariableType::Point3: return graph_.point3(key);
      default: break;
    }
  }
  const AlignedBox3 box = boundingBox(key);
  if (box.isEmpty()) throw InvalidArgument("scene node " + name(key) + " has no position");
  return box.center();
}

std::optional<Key> SceneGraph::roomAt(const Vector3& p, double tolerance) const {
  return roomsAt({p}, tolerance).front();
}

std::vector<std::optional<Key>> SceneGraph::roomsAt(const std::vector<Vector3>& points, double tolerance) const {
  struct Candidate {
    Key key;
    std::vector<Vector2> polygon;
    AlignedBox3 box;
    double area;
  };
  std::vector<Candidate> rooms;
  for (Key room : nodes(Layer::Room)) {
    std::optional<std::vector<Vector2>> fp = findFootprint(room);
    if (!fp) continue;  // no walls yet, or walls that cut out no polygon: no point is in it
    const double a = detail::polygonArea(*fp);
    rooms.push_back({room, std::move(*fp), boundingBox(room), a});
  }
  // Smallest first, so the first room that contains a point is the answer.
  std::stable_sort(rooms.begin(), rooms.end(), [](const Candidate& x, const Candidate& y) { return x.area < y.area; });
  const Vector3 margin(tolerance, tolerance, 0);
  std::vector<std::optional<Key>> out;
  out.reserve(points.size());
  for (const Vector3& p : points) {
    std::optional<Key> found;
    double nearest = tolerance;
    for (const Candidate& c : rooms) {
      if (!AlignedBox3(c.box.min() - margin, c.box.max() + margin).contains(p)) continue;
      if (detail::polygonContains(c.polygon, p.head<2>())) {
        found = c.key;
        break;
      }
      if (tolerance <= 0) continue;
      const double d = detail::distanceToBoundary(c.polygon, p.head<2>());
      if (d <= nearest) found = c.key, nearest = d;
    }
    out.push_back(found);
  }
  return out;
}

std::vector<Key> SceneGraph::nearest(Layer layer, const Vector3& p, std::size_t k) const {
  std::vector<std::pair<double, Key>> scored;
  for (Key key : nodes(layer)) scored.emplace_back((position(key) - p).squaredNorm(), key);
  const std::size_t n = std::min(k, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + static_cast<std::ptrdiff_t>(n), scored.end());
  std::vector<Key> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back(scored[i].second);
  return out;
}

std::vector<Key> SceneGraph::adjacentRooms(Key room, double wall_gap, double min_shared) const {
  std::set<Key> out;
  for (const Door& d : doors_) {
    if (d.a == room) out.insert(d.b);
    if (d.b == room) out.insert(d.a);
  }
  const auto fp = footprint(room);
  const AlignedBox3 box = boundingBox(room);
  for (Key other : nodes(Layer::Room)) {
    if (other == room || out.count(other)) continue;
    const std::optional<std::vector<Vector2>> other_fp = findFootprint(other);
    if (!other_fp) continue;
    // Walls are shared on one floor: rooms under different floors never are, and without floors the height
    // ranges must overlap.
    const std::optional<Key> floor = floorOf(room), other_floor = floorOf(other);
    if (floor && other_floor && floor != other_floor) continue;
    const AlignedBox3 other_box = boundingBox(other);
    if (other_box.min().z() > box.max().z() || other_box.max().z() < box.min().z()) continue;
    if (detail::polygonsShareEdge(fp, *other_fp, wall_gap, min_shared)) out.insert(other);
  }
  return {out.begin(), out.end()};
}

std::vector<Key> SceneGraph::path(Key a, Key b) const {
  node(a);
  node(b);
  std::map<Key, Key> came_from{{a, a}};
  std::deque<Key> queue{a};
  while (!queue.empty()) {
    const Key r = queue.front();
    queue.pop_front();
    if (r == b) break;
    std::set<Key> next;  // in key order, so equal-length paths are chosen deterministically
    for (const Door& d : doors_) {
      if (d.a == r) next.insert(d.b);
      if (d.b == r) next.insert(d.a);
    }
    for (Key n : next) {
      if (came_from.emplace(n, r).second) queue.push_back(n);
    }
  }
  if (!came_from.count(b)) return {};
  std::vector<Key> out{b};
  while (out.back() != a) out.push_back(came_from.at(out.back()));
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace strata
