#include "room_layer.h"

#include <algorithm>
#include <cmath>

#include "extent.h"
#include "strata/graph/floor_room_factor.h"
#include "strata/graph/room_planes_factor.h"

namespace strata {
namespace {

std::vector<std::pair<Key, Key>> wallPairs(const DetectedRoom& d, const std::vector<MapPlane>& planes) {
  std::vector<std::pair<Key, Key>> pairs;
  for (std::size_t i = 0; i + 1 < d.walls.size(); i += 2)
    pairs.emplace_back(planes[d.walls[i]].key, planes[d.walls[i + 1]].key);
  return pairs;
}

std::vector<Key> sortedWalls(const std::vector<std::pair<Key, Key>>& pairs) {
  std::vector<Key> walls;
  for (const auto& [a, b] : pairs) walls.insert(walls.end(), {a, b});
  std::sort(walls.begin(), walls.end());
  return walls;
}

// The room's walls for the scene graph; a corridor's ends are where its footprint reaches along the first wall.
RoomWalls roomWalls(const DetectedRoom& d, const std::vector<std::pair<Key, Key>>& pairs, const Plane3& first_wall) {
  RoomWalls w;
  w.pairs = pairs;
  if (pairs.size() == 1) {
    const Vector2 n = first_wall.normal().head<2>().normalized();
    const Vector2 u(-n.y(), n.x());
    w.along_min = 1e300;
    w.along_max = -1e300;
    for (const Vector2& c : d.footprint) {
      w.along_min = std::min(w.along_min, u.dot(c));
      w.along_max = std::max(w.along_max, u.dot(c));
    }
  }
  return w;
}

const MapPlane& planeOf(const std::vector<MapPlane>& planes, Key key) {
  return *std::find_if(planes.begin(), planes.end(), [&](const MapPlane& p) { return p.key == key; });
}

}  // namespace

RoomLayer::RoomLayer(const RoomLayerOptions& options, SceneGraph& scene, const FloorLayer& floors)
    : options_(options), scene_(scene), graph_(scene.graph()), floors_(floors) {}

std::vector<RobotPath> RoomLayer::paths(std::size_t keyframes) const {
  std::vector<RobotPath> out;
  for (std::size_t k = 0; k < keyframes; ++k) {
    const int floor = floors_.floorOf(k);
    if (floor < 0) continue;
    if (out.empty() || out.back().floor != floor || floors_.floorOf(k - 1) != floor) out.push_back({floor, {}});
    out.back().points.push_back(graph_.pose3(X(k)).translation().head<2>());
  }
  return out;
}

void RoomLayer::detect(const std::vector<MapPlane>& planes, std::size_t keyframes) {
  std::vector<bool> kept(rooms_.size(), false);
  for (const DetectedRoom& d : detectRooms(planes, options_.detection, paths(keyframes))) {
    const auto pairs = wallPairs(d, planes);
    const std::vector<Key> walls = sortedWalls(pairs);
    const auto same = std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) { return r.walls == walls; });
    const RoomWalls room_walls = roomWalls(d, pairs, graph_.plane3(pairs[0].first));
    Key key = R(0);
    if (same != rooms_.end()) {
      kept[static_cast<std::size_t>(same - rooms_.begin())] = true;
      key = same->key;
    } else {
      const double height =
          d.floor >= 0 ? floors_.travelHeight(d.floor) : planeOf(planes, pairs[0].first).sensor_height;
      key = add(pairs, d.floor, d.corridor, 0.5 * (room_walls.along_min + room_walls.along_max), height);
      graph_.setPoint3(key, Vector3(d.center.x(), d.center.y(), graph_.point3(key).z()));
      kept.push_back(true);
    }
    // A rectangle (or strip) the walls really cut out, or the room goes below.
    const bool has_extent = room_walls.pairs.size() > 1 || room_walls.along_max > room_walls.along_min;
    if (has_extent) scene_.setRoomWalls(key, room_walls);
    if (!has_extent || !scene_.findFootprint(key)) {
      const auto room = std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) { return r.key == key; });
      kept[static_cast<std::size_t>(room - rooms_.begin())] = false;
    }
  }
  for (std::size_t i = rooms_.size(); i-- > 0;) {
    if (!kept[i]) drop(i);
  }
}

void RoomLayer::dropRoomsOn(Key wall) {
  for (std::size_t r = rooms_.size(); r-- > 0;) {
    if (std::binary_search(rooms_[r].walls.begin(), rooms_[r].walls.end(), wall)) drop(r);
  }
}

void RoomLayer::adoptPlanes(const std::vector<MapPlane>& planes) {
  for (const MapPlane& p : planes) {
    Key parent = floors_.home(p.floor);
    const auto room = std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) {
      return std::binary_search(r.walls.begin(), r.walls.end(), p.key);
    });
    if (room != rooms_.end()) parent = room->key;
    scene_.setParent(p.key, parent);
  }
}

Key RoomLayer::add(const std::vector<std::pair<Key, Key>>& pairs, int floor, bool corridor, double along,
                   double height) {
  MapRoom r;
  r.key = R(next_room_++);
  r.floor = floor;
  r.walls = sortedWalls(pairs);
  graph_.addPoint3(r.key, Vector3(0, 0, height));
  scene_.addNode(r.key, RoomNode{corridor ? RoomKind::Corridor : RoomKind::Room, {}, {}}, floors_.home(floor));
  // A corridor's centre is held loosely along it, where it was detected (its walls say nothing about that).
  auto planes_factor =
      corridor ? std::make_shared<RoomPlanesFactor>(r.key, pairs[0], options_.centre_sigma, options_.parallel_sigma,
                                                    along, options_.corridor_along_sigma)
               : std::make_shared<RoomPlanesFactor>(r.key, pairs, options_.centre_sigma, options_.parallel_sigma);
  if (options_.loss_scale > 0) planes_factor->setLoss(RobustLoss::huber(options_.loss_scale));
  r.planes_factor = graph_.add(planes_factor);
  if (floor >= 0) r.floor_factor = graph_.emplace<FloorRoomFactor>(floors_.key(floor), r.key, options_.height_sigma);
  rooms_.push_back(r);
  return r.key;
}

void RoomLayer::drop(std::size_t index) {
  const MapRoom r = rooms_[index];
  for (Key child : scene_.children(r.key)) scene_.setParent(child, floors_.home(r.floor));
  scene_.removeNode(r.key);
  graph_.remove(r.planes_factor);
  if (r.floor_factor) graph_.remove(*r.floor_factor);
  graph_.removeVariable(r.key);
  rooms_.erase(rooms_.begin() + static_cast<std::ptrdiff_t>(index));
}

void RoomLayer::setActive() {
  for (const MapRoom& r : rooms_) {
    const bool moving = std::any_of(r.walls.begin(), r.walls.end(), [&](Key w) { return !graph_.isConstant(w); });
    graph_.setConstant(r.key, !moving);
  }
}

void RoomLayer::releaseAll() {
  for (const MapRoom& r : rooms_) graph_.setConstant(r.key, false);
}

void RoomLayer::placeKeyframes(std::size_t keyframes) {
  // The optimization moved the walls: a room whose walls no longer cut out a polygon is dropped, not queried.
  for (std::size_t r = rooms_.size(); r-- > 0;) {
    if (!scene_.findFootprint(rooms_[r].key)) drop(r);
  }
  std::vector<Vector3> positions;
  for (std::size_t k = 0; k < keyframes; ++k) positions.push_back(graph_.pose3(X(k)).translation());
  classifyStairwells(positions);
  placeInRooms(positions);
}

// A room in which the robot climbed (on the stairs next to its floor) is a stairwell; a corridor where the stairs
// only begin is not.
void RoomLayer::classifyStairwells(const std::vector<Vector3>& positions) {
  const double separation = floors_.options().floor_separation;
  for (const MapRoom& r : rooms_) {
    const std::vector<Vector2> footprint = scene_.footprint(r.key);
    const double h = graph_.point3(r.key).z();
    double lowest = 1e300, highest = -1e300;
    for (std::size_t k = 0; k < positions.size(); ++k) {
      const Vector3& p = positions[k];
      if (floors_.floorOf(k) >= 0 || std::abs(p.z() - h) > separation ||
          !detail::insideConvex(footprint, p.head<2>())) {
        continue;
      }
      lowest = std::min(lowest, p.z());
      highest = std::max(highest, p.z());
    }
    RoomNode room = scene_.get<RoomNode>(r.key);
    if (highest - lowest >= options_.stairwell_min_climb * separation) {
      room.kind = RoomKind::Stairwell;
    } else if (room.kind == RoomKind::Stairwell) {
      room.kind = room.walls.pairs.size() == 1 ? RoomKind::Corridor : RoomKind::Room;
    }
    scene_.setAttributes(r.key, room);
  }
}

void RoomLayer::placeInRooms(const std::vector<Vector3>& positions) {
  const std::vector<std::optional<Key>> rooms = scene_.roomsAt(positions);
  scene_.clearDoors();
  std::optional<Key> previous;
  std::size_t previous_k = 0;
  for (std::size_t k = 0; k < positions.size(); ++k) {
    scene_.setParent(X(k), rooms[k] ? *rooms[k] : floors_.home(floors_.floorOf(k)));
    if (!rooms[k]) continue;
    if (previous && *previous != *rooms[k] && k - previous_k <= static_cast<std::size_t>(options_.door_max_gap)) {
      const Vector3 at = 0.5 * (positions[previous_k] + positions[k]);
      const bool known = std::any_of(scene_.doors().begin(), scene_.doors().end(), [&](const Door& d) {
        const bool same_pair = (d.a == *previous && d.b == *rooms[k]) || (d.b == *previous && d.a == *rooms[k]);
        return same_pair && (d.position - at).norm() < options_.door_merge_distance;
      });
      if (!known) scene_.addDoor({*previous, *rooms[k], at});
    }
    previous = rooms[k];
    previous_k = k;
  }
}

}  // namespace strata
