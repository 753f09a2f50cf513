// The Mapper's room layer: rooms and corridors from the room detector, kept in line with the walls as they settle,
// and the placement of keyframes and walls in the hierarchy.
#include <algorithm>
#include <cmath>

#include "extent.h"
#include "strata/core/errors.h"
#include "strata/graph/coplanar_factor.h"
#include "strata/graph/floor_room_factor.h"
#include "strata/graph/room_planes_factor.h"
#include "strata/mapping/mapper.h"
#include "strata/mapping/room_detector.h"

namespace strata {
namespace {

std::vector<std::pair<Key, Key>> wallPairs(const DetectedRoom& d, const std::vector<MapPlane>& planes) {
  std::vector<std::pair<Key, Key>> pairs;
  for (std::size_t i = 0; i + 1 < d.walls.size(); i += 2) pairs.emplace_back(planes[d.walls[i]].key, planes[d.walls[i + 1]].key);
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

}  // namespace

std::optional<Key> Mapper::homeOf(int floor) const {
  if (floor >= 0 && floor < static_cast<int>(floors_.size())) return floors_[floor].key;
  return B(0);
}

void Mapper::updateRooms() {
  mergeDuplicatePlanes();
  const std::vector<MapPlane> planes = this->planes();
  for (const MapPlane& p : planes) setPlaneKind(p.key, p.kind);
  std::vector<bool> kept(rooms_.size(), false);
  std::vector<RobotPath> paths;
  for (std::size_t k = 0; k < floor_of_.size(); ++k) {
    if (floor_of_[k] < 0) continue;
    if (paths.empty() || paths.back().floor != floor_of_[k] || floor_of_[k - 1] != floor_of_[k]) paths.push_back({floor_of_[k], {}});
    paths.back().points.push_back(pose(k).translation().head<2>());
  }
  for (const DetectedRoom& d : detectRooms(planes, {}, paths)) {
    const auto pairs = wallPairs(d, planes);
    const std::vector<Key> walls = sortedWalls(pairs);
    auto same = std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) { return r.walls == walls; });
    Key key = R(0);
    if (same != rooms_.end()) {
      kept[same - rooms_.begin()] = true;
      key = same->key;
    } else {
      const RoomWalls walls = roomWalls(d, pairs, graph_.plane3(pairs[0].first));
      key = roomFor(pairs, d.floor, d.corridor, 0.5 * (walls.along_min + walls.along_max));
      graph_.setPoint3(key, Vector3(d.center.x(), d.center.y(), graph_.point3(key).z()));
      kept.push_back(true);
    }
    // A rectangle the walls really cut out, or the room is dropped below.
    const RoomWalls room_walls = roomWalls(d, pairs, graph_.plane3(pairs[0].first));
    const bool strip = room_walls.pairs.size() > 1 || room_walls.along_max > room_walls.along_min;
    if (strip) scene_.setRoomWalls(key, room_walls);
    if (!strip || !scene_.findFootprint(key)) {
      kept[std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) { return r.key == key; }) - rooms_.begin()] = false;
    }
  }
  for (std::size_t i = rooms_.size(); i-- > 0;) {
    if (!kept[i]) dropRoom(i);
  }
  tieWallsAcrossFloors(planes);
  // Each wall under the (first) room it bounds, the other planes under their floor.
  for (const MapPlane& p : planes) {
    std::optional<Key> parent = homeOf(p.floor);
    for (const MapRoom& r : rooms_) {
      if (std::binary_search(r.walls.begin(), r.walls.end(), p.key)) {
        parent = r.key;
        break;
      }
    }
    scene_.setParent(p.key, parent);
  }
}

void Mapper::tieWallsAcrossFloors(const std::vector<MapPlane>& planes) {
  tied_.resize(planes_.size(), false);
  const double cos_gate = std::cos(options_.tie_angle_deg * M_PI / 180);
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const MapPlane& p = planes[i];
    if (tied_[p.key.index()] || p.kind != PlaneKind::Wall || p.floor <= 0 || p.observations < options_.tie_min_observations) continue;
    const Vector2 u = Vector2(-p.plane.normal().y(), p.plane.normal().x()).normalized();
    const auto [p0, p1] = detail::spanAlong(p.extent_min, p.extent_max, u);
    // The nearest floor below with a matching wall, the best-aligned one there.
    int best = -1;
    double best_offset = options_.tie_distance_gate;
    for (std::size_t j = 0; j < planes.size(); ++j) {
      const MapPlane& q = planes[j];
      if (q.kind != PlaneKind::Wall || q.floor >= p.floor || (best >= 0 && q.floor < planes[best].floor)) continue;
      if (q.plane.normal().dot(p.plane.normal()) < cos_gate) continue;
      const double offset = std::abs(q.plane.distance() - p.plane.distance());
      const auto [q0, q1] = detail::spanAlong(q.extent_min, q.extent_max, u);
      if (std::min(p1, q1) - std::max(p0, q0) < options_.tie_min_overlap) continue;
      if ((best >= 0 && q.floor > planes[best].floor) || offset < best_offset) {
        if (offset >= options_.tie_distance_gate) continue;
        best = static_cast<int>(j);
        best_offset = offset;
      }
    }
    if (best < 0) continue;
    auto tie = std::make_shared<CoplanarFactor>(planes[best].key, p.key, options_.tie_normal_sigma, options_.tie_distance_sigma);
    tie->setLoss(RobustLoss::huber(2.0));
    graph_.add(tie);
    tied_[p.key.index()] = true;
  }
}

Key Mapper::roomFor(const std::vector<std::pair<Key, Key>>& pairs, int floor, bool corridor, double along) {
  MapRoom r;
  r.key = R(next_room_++);
  r.floor = floor;
  r.walls = sortedWalls(pairs);
  const double height = floor >= 0 ? graph_.scalar(floors_[floor].key) : planes_.at(pairs[0].first.index()).sensor_height;
  graph_.addPoint3(r.key, Vector3(0, 0, height));
  scene_.addNode(r.key, RoomNode{corridor ? RoomKind::Corridor : RoomKind::Room, {}}, homeOf(floor));
  // A corridor's centre is held loosely along it, where it was detected (its walls say nothing about that).
  auto planes_factor =
      corridor ? std::make_shared<RoomPlanesFactor>(r.key, pairs[0], options_.room_centre_sigma, options_.room_parallel_sigma,
                                                    along, 1.0)
               : std::make_shared<RoomPlanesFactor>(r.key, pairs, options_.room_centre_sigma, options_.room_parallel_sigma);
  if (options_.room_loss_scale > 0) planes_factor->setLoss(RobustLoss::huber(options_.room_loss_scale));
  r.planes_factor = graph_.add(planes_factor);
  if (floor >= 0) r.floor_factor = graph_.emplace<FloorRoomFactor>(floors_[floor].key, r.key, options_.floor_sigma);
  rooms_.push_back(r);
  return r.key;
}

void Mapper::dropRoom(std::size_t index) {
  const MapRoom r = rooms_[index];
  for (Key child : scene_.children(r.key)) scene_.setParent(child, homeOf(r.floor));
  scene_.removeNode(r.key);
  graph_.remove(r.planes_factor);
  if (r.floor_factor) graph_.remove(*r.floor_factor);
  graph_.removeVariable(r.key);
  rooms_.erase(rooms_.begin() + static_cast<std::ptrdiff_t>(index));
}

void Mapper::placeInRooms() {
  for (const MapPlane& p : planes()) setPlaneKind(p.key, p.kind);
  // The optimization moved the walls: a room whose walls no longer cut out a polygon is dropped, not queried.
  for (std::size_t r = rooms_.size(); r-- > 0;) {
    if (!scene_.findFootprint(rooms_[r].key)) dropRoom(r);
  }
  std::vector<Vector3> positions;
  for (std::size_t k = 0; k < keyframes_; ++k) positions.push_back(pose(k).translation());
  // A room in which the robot climbed (over half the floor separation, on the stairs next to its floor) is a
  // stairwell; a corridor where the stairs only begin is not.
  for (const MapRoom& r : rooms_) {
    const std::vector<Vector2> footprint = scene_.footprint(r.key);
    const double h = graph_.point3(r.key).z();
    double lowest = 1e300, highest = -1e300;
    for (std::size_t k = 0; k < floor_of_.size(); ++k) {
      const Vector3& p = positions[k];
      if (floor_of_[k] >= 0 || std::abs(p.z() - h) > options_.floor_separation || !detail::insideConvex(footprint, p.head<2>())) {
        continue;
      }
      lowest = std::min(lowest, p.z());
      highest = std::max(highest, p.z());
    }
    const double climbed = highest - lowest;
    RoomNode room = scene_.get<RoomNode>(r.key);
    if (climbed >= 0.5 * options_.floor_separation) {
      room.kind = RoomKind::Stairwell;
    } else if (room.kind == RoomKind::Stairwell) {
      room.kind = room.walls.pairs.size() == 1 ? RoomKind::Corridor : RoomKind::Room;
    }
    scene_.setAttributes(r.key, room);
  }
  const std::vector<std::optional<Key>> rooms = scene_.roomsAt(positions);
  scene_.clearDoors();
  std::optional<Key> previous;
  std::size_t previous_k = 0;
  for (std::size_t k = 0; k < keyframes_; ++k) {
    const int floor = floor_of_.empty() ? -1 : floor_of_[k];
    scene_.setParent(X(k), rooms[k] ? rooms[k] : homeOf(floor));
    if (!rooms[k]) continue;
    if (previous && *previous != *rooms[k] && k - previous_k <= static_cast<std::size_t>(options_.door_max_gap)) {
      const Vector3 at = 0.5 * (positions[previous_k] + positions[k]);
      const bool known = std::any_of(scene_.doors().begin(), scene_.doors().end(), [&](const Door& d) {
        const bool same_pair = (d.a == *previous && d.b == *rooms[k]) || (d.b == *previous && d.a == *rooms[k]);
        return same_pair && (d.position - at).norm() < 1.5;
      });
      if (!known) scene_.addDoor({*previous, *rooms[k], at});
    }
    previous = rooms[k];
    previous_k = k;
  }
}

}  // namespace strata
