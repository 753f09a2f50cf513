#include "room_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "extent.h"
#include "strata/core/angles.h"
#include "strata/graph/floor_room_factor.h"
#include "strata/graph/room_planes_factor.h"
#include "strata/graph/room_walls_factor.h"
#include "strata/mapping/room_use.h"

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

// How much of a polygon lies inside a convex one, and their IoU: one clipping for both.
struct Overlap {
  double inside = 0, iou = 0;
};

Overlap overlapWithConvex(const std::vector<Vector2>& polygon, const std::vector<Vector2>& convex) {
  Overlap o;
  o.inside = detail::areaInsideConvex(polygon, convex);
  const double uni = detail::polygonArea(polygon) + detail::polygonArea(convex) - o.inside;
  o.iou = uni > 0 ? o.inside / uni : 0.0;
  return o;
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

void RoomLayer::addKeyframe(std::size_t k, const std::vector<Eigen::Vector3f>& scan, const SE3& T_body_lidar) {
  if (scans_.size() <= k) scans_.resize(k + 1);
  if (options_.free_space_rooms) scans_[k] = summarizeScan(scan, T_body_lidar, 0, options_.free_space);
}

void RoomLayer::detect(const std::vector<MapPlane>& planes, std::size_t keyframes) {
  std::vector<DetectedRoom> detected = detectRooms(planes, options_.detection, paths(keyframes));
  Regions regions;
  if (options_.free_space_rooms) regions = freeSpaceRegions(planes, keyframes);
  dropDuplicates(&detected, planes);
  dropContradicted(&detected, regions);
  std::vector<bool> kept(rooms_.size(), false);
  for (const DetectedRoom& d : detected) keepWallPairRoom(d, planes, &kept);
  for (const auto& floor_regions : regions) {
    const auto floor = floor_regions.first;  // a name of its own: a lambda may not capture a structured binding
    for (const FreeSpaceRegion& region : floor_regions.second) {
      // A region a wall-pair room matches is that room; one that lies partly inside a wall-pair room is a piece
      // of it (seen through its door, or cut off by furniture), not a room of its own.
      constexpr double kPieceShare = 0.3;
      const bool matched = std::any_of(detected.begin(), detected.end(), [&](const DetectedRoom& d) {
        if (d.floor != floor) return false;
        const Overlap o = overlapWithConvex(region.outline, d.footprint);
        return o.iou >= options_.region_match_iou || o.inside >= kPieceShare * region.area;
      });
      if (!matched) keepRegionRoom(floor, region, planes, &kept);
    }
  }
  for (std::size_t i = rooms_.size(); i-- > 0;) {
    if (!kept[i]) drop(i);
  }
}

void RoomLayer::keepWallPairRoom(const DetectedRoom& d, const std::vector<MapPlane>& planes, std::vector<bool>* kept) {
  const auto pairs = wallPairs(d, planes);
  const std::vector<Key> walls = sortedWalls(pairs);
  const auto same =
      std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) { return !r.any_shape && r.walls == walls; });
  const RoomWalls room_walls = roomWalls(d, pairs, graph_.plane3(pairs[0].first));
  Key key = R(0);
  if (same != rooms_.end()) {
    (*kept)[static_cast<std::size_t>(same - rooms_.begin())] = true;
    key = same->key;
  } else {
    const double height = d.floor >= 0 ? floors_.travelHeight(d.floor) : planeOf(planes, pairs[0].first).sensor_height;
    key = add(pairs, d.floor, d.corridor, 0.5 * (room_walls.along_min + room_walls.along_max), height);
    graph_.setPoint3(key, Vector3(d.center.x(), d.center.y(), graph_.point3(key).z()));
    kept->push_back(true);
  }
  // A rectangle (or strip) the walls really cut out, or the room goes below.
  const bool has_extent = room_walls.pairs.size() > 1 || room_walls.along_max > room_walls.along_min;
  if (has_extent) scene_.setRoomWalls(key, room_walls);
  if (!has_extent || !scene_.findFootprint(key)) {
    const auto room = std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) { return r.key == key; });
    (*kept)[static_cast<std::size_t>(room - rooms_.begin())] = false;
  }
}

RoomLayer::Regions RoomLayer::freeSpaceRegions(const std::vector<MapPlane>& planes, std::size_t keyframes) const {
  std::map<int, FloorFreeSpace> seen;  // by floor: the inputs now
  std::vector<std::pair<std::size_t, Vector3>> on_stairs;
  for (std::size_t k = 0; k < std::min(keyframes, scans_.size()); ++k) {
    const int floor = floors_.floorOf(k);
    if (floor < 0) on_stairs.emplace_back(k, graph_.pose3(X(k)).translation());
    if (floor < 0 || scans_[k].range.empty()) continue;
    seen[floor].keyframes.push_back(k);
    seen[floor].poses.push_back(graph_.pose3(X(k)).matrix());
  }
  Regions out;
  const auto same_walls = [](const std::vector<WallSegment>& x, const std::vector<WallSegment>& y) {
    return std::equal(x.begin(), x.end(), y.begin(), y.end(),
                      [](const WallSegment& u, const WallSegment& v) { return u.a == v.a && u.b == v.b; });
  };
  for (auto& [floor, now] : seen) {
    std::vector<WallSegment>& walls = now.walls;
    for (const MapPlane& p : planes) {
      if (p.kind != PlaneKind::Wall || p.floor != floor) continue;
      const Vector2 n = p.plane.normal().head<2>();
      if (n.norm() < 0.5) continue;
      const Vector2 u = Vector2(-n.y(), n.x()).normalized();
      const Vector2 on_line = -p.plane.distance() * n / n.squaredNorm();
      const auto [lo, hi] = detail::spanAlong(p.extent_min, p.extent_max, u);
      walls.push_back({on_line + (lo - u.dot(on_line)) * u, on_line + (hi - u.dot(on_line)) * u});
    }
    now.flights = flightsNear(floor, on_stairs);
    FloorFreeSpace& last = free_space_[floor];
    if (last.keyframes != now.keyframes || last.poses != now.poses || !same_walls(last.walls, now.walls) ||
        last.flights != now.flights) {
      std::vector<SE3> poses;
      std::vector<FreeSpaceScan> scans;
      for (std::size_t k : now.keyframes) {
        poses.push_back(graph_.pose3(X(k)));
        scans.push_back(scans_[k]);
      }
      now.regions = segmentFreeSpace(poses, scans, walls, options_.free_space, now.flights);
      last = std::move(now);
    }
    out[floor] = last.regions;
  }
  return out;
}

// The robot's paths on the stairs (keyframes on no floor, consecutive but for kStairGap) within a storey of `floor`,
// in x-y: the flights that climb to or from it.
std::vector<std::vector<Vector2>> RoomLayer::flightsNear(
    int floor, const std::vector<std::pair<std::size_t, Vector3>>& on_stairs) const {
  std::vector<std::vector<Vector2>> flights;
  const double height = floors_.travelHeight(floor), storey = storeyHeight(floor);
  std::size_t last = 0;
  for (const auto& [k, p] : on_stairs) {
    if (std::abs(p.z() - height) > storey) continue;
    if (flights.empty() || k - last > kStairGap) flights.emplace_back();
    flights.back().push_back(p.head<2>());
    last = k;
  }
  return flights;
}

// Two wall-pair detections in one place (a wall mapped as two planes a few centimetres apart pairs with the
// facing wall twice) are one room: the one the map has already, else the first. One place, one room: footprints
// overlapping by region_match_iou or more.
void RoomLayer::dropDuplicates(std::vector<DetectedRoom>* detected, const std::vector<MapPlane>& planes) const {
  const auto known = [&](const DetectedRoom& d) {
    const std::vector<Key> walls = sortedWalls(wallPairs(d, planes));
    return std::any_of(rooms_.begin(), rooms_.end(),
                       [&](const MapRoom& r) { return !r.any_shape && r.walls == walls; });
  };
  std::vector<bool> duplicate(detected->size(), false);
  for (std::size_t i = 0; i < detected->size(); ++i) {
    for (std::size_t j = i + 1; j < detected->size() && !duplicate[i]; ++j) {
      const DetectedRoom &a = (*detected)[i], &b = (*detected)[j];
      if (duplicate[j] || a.floor != b.floor ||
          overlapWithConvex(a.footprint, b.footprint).iou < options_.region_match_iou)
        continue;
      duplicate[known(b) && !known(a) ? i : j] = true;
    }
  }
  std::vector<DetectedRoom> kept;
  for (std::size_t i = 0; i < detected->size(); ++i) {
    if (!duplicate[i]) kept.push_back(std::move((*detected)[i]));
  }
  *detected = std::move(kept);
}

// A wall-pair room is no room when the free space says otherwise: it spans two regions or more (each with
// contradiction_share of its own area inside the room), or it lies mostly inside one region that it does not match
// (a part of an L or of an open hall) or that reaches out of it by a room's area (free_space.min_area).
void RoomLayer::dropContradicted(std::vector<DetectedRoom>* detected, const Regions& regions) const {
  constexpr double kMinRegionArea = 2.0;  // [m^2] smaller regions (a closet's corner) contradict nothing
  const auto contradicted = [&](const DetectedRoom& d) {
    const auto on_floor = regions.find(d.floor);
    if (on_floor == regions.end()) return false;
    const double area = detail::polygonArea(d.footprint);
    int spanned = 0;
    for (const FreeSpaceRegion& r : on_floor->second) {
      if (r.area < kMinRegionArea) continue;
      const Overlap o = overlapWithConvex(r.outline, d.footprint);
      const double inside = o.inside;
      spanned += inside >= options_.contradiction_share * detail::polygonArea(r.outline);
      // Mostly inside the region, and the region is another room or reaches out of this one by a room's area
      // (across a wall the walls' pairing took for the room's, a shelf's face or a wall with a wide opening).
      if (inside >= options_.contradiction_share * area &&
          (o.iou < options_.region_match_iou ||
           detail::polygonArea(r.outline) - inside >= options_.free_space.min_area)) {
        return true;
      }
    }
    return spanned >= 2;
  };
  detected->erase(std::remove_if(detected->begin(), detected->end(), contradicted), detected->end());
}

std::vector<Key> RoomLayer::boundingWalls(int floor, const FreeSpaceRegion& region,
                                          const std::vector<MapPlane>& planes) const {
  constexpr double kMinEdge = 0.5, kMinOverlap = 0.3;  // [m]
  constexpr std::size_t kMaxWalls = 7;                 // a RoomWallsFactor joins the centre and at most 7 walls
  const double max_sin = std::sin(deg2rad(options_.wall_snap_deg));
  std::map<Key, double> along;  // wall -> length of outline it runs along
  const std::vector<Vector2>& o = region.outline;
  for (std::size_t i = 0; i < o.size(); ++i) {
    const Vector2 a = o[i], b = o[(i + 1) % o.size()];
    if ((b - a).norm() < kMinEdge) continue;
    const Vector2 e = (b - a).normalized(), mid = 0.5 * (a + b);
    for (const MapPlane& p : planes) {
      if (p.kind != PlaneKind::Wall || p.floor != floor) continue;
      const Vector2 n = p.plane.normal().head<2>();
      if (n.norm() < 0.5 || std::abs(n.normalized().dot(e)) > max_sin) continue;
      const auto dist = [&](const Vector2& q) {
        return p.plane.signedDistance(Vector3(q.x(), q.y(), p.sensor_height));
      };
      if (std::abs(dist(mid)) > options_.wall_snap_distance || dist(region.inside) <= 0) continue;
      const auto [lo, hi] = detail::spanAlong(p.extent_min, p.extent_max, e);
      const double overlap = std::min(hi, std::max(e.dot(a), e.dot(b))) - std::max(lo, std::min(e.dot(a), e.dot(b)));
      if (overlap >= kMinOverlap) along[p.key] += overlap;
    }
  }
  std::vector<std::pair<double, Key>> ranked;
  for (const auto& [key, length] : along) ranked.emplace_back(-length, key);
  std::sort(ranked.begin(), ranked.end());
  std::vector<Key> walls;
  for (std::size_t i = 0; i < std::min(kMaxWalls, ranked.size()); ++i) walls.push_back(ranked[i].second);
  std::sort(walls.begin(), walls.end());
  return walls;
}

// A RoomWallsFactor holding the room's centre where it is from each wall.
FactorId RoomLayer::tieToWalls(Key room, const std::vector<Key>& walls) {
  std::vector<double> offsets;
  for (Key w : walls) offsets.push_back(graph_.plane3(w).signedDistance(graph_.point3(room)));
  auto factor = std::make_shared<RoomWallsFactor>(room, walls, offsets, options_.centre_sigma);
  if (options_.loss_scale > 0) factor->setLoss(RobustLoss::huber(options_.loss_scale));
  return graph_.add(factor);
}

void RoomLayer::keepRegionRoom(int floor, const FreeSpaceRegion& region, const std::vector<MapPlane>& planes,
                               std::vector<bool>* kept) {
  const std::vector<Key> walls = boundingWalls(floor, region, planes);
  const double min_sin = std::sin(deg2rad(30.0));
  bool crossing = false;  // two walls not parallel: they fix the centre in x-y
  for (Key a : walls) {
    for (Key b : walls) {
      const Vector3 na = graph_.plane3(a).normal(), nb = graph_.plane3(b).normal();
      crossing = crossing || std::abs(na.x() * nb.y() - na.y() * nb.x()) > min_sin;
    }
  }
  if (!crossing) return;
  // The same room as before when each holds the other's inside point.
  const auto same = std::find_if(rooms_.begin(), rooms_.end(), [&](const MapRoom& r) {
    if (!r.any_shape || r.floor != floor || (*kept)[static_cast<std::size_t>(&r - rooms_.data())]) return false;
    const std::optional<std::vector<Vector2>> fp = scene_.findFootprint(r.key);
    return fp && detail::insidePolygon(*fp, region.inside) &&
           detail::insidePolygon(region.outline, graph_.point3(r.key).head<2>());
  });
  Key key = R(0);
  if (same != rooms_.end()) {
    (*kept)[static_cast<std::size_t>(same - rooms_.begin())] = true;
    key = same->key;
    if (same->walls != walls) {
      graph_.remove(same->planes_factor);
      same->walls = walls;
      same->planes_factor = tieToWalls(key, walls);
    }
  } else {
    MapRoom r;
    r.key = key = R(next_room_++);
    r.floor = floor;
    r.walls = walls;
    r.any_shape = true;
    // Long and narrow (no wider than a corridor, corridor_ratio times as long as wide): a corridor.
    const double width = 2 * region.clearance;
    r.corridor =
        width <= options_.max_corridor_width && region.area >= options_.detection.corridor_ratio * width * width;
    graph_.addPoint3(key, Vector3(region.inside.x(), region.inside.y(), floors_.travelHeight(floor)));
    RoomNode node;
    node.kind = r.corridor ? RoomKind::Corridor : RoomKind::Room;
    scene_.addNode(key, node, floors_.home(floor));
    r.planes_factor = tieToWalls(key, walls);
    r.floor_factor = graph_.emplace<FloorRoomFactor>(floors_.key(floor), key, options_.height_sigma);
    rooms_.push_back(r);
    kept->push_back(true);
  }
  RoomNode node = scene_.get<RoomNode>(key);
  node.outline_walls = walls;
  node.outline.clear();
  const Vector2 centre = graph_.point3(key).head<2>();
  for (const Vector2& c : region.outline) node.outline.push_back(c - centre);
  scene_.setAttributes(key, node);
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
  r.corridor = corridor;
  graph_.addPoint3(r.key, Vector3(0, 0, height));
  scene_.addNode(r.key, RoomNode{corridor ? RoomKind::Corridor : RoomKind::Room, {}, {}, {}, {}}, floors_.home(floor));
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

// The height from a floor to the nearest other one (what a flight of stairs from it climbs); floor_separation with
// one floor.
double RoomLayer::storeyHeight(int floor) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; floor >= 0 && f < floors_.count(); ++f) {
    if (static_cast<int>(f) != floor)
      best = std::min(best, std::abs(floors_.travelHeight(static_cast<int>(f)) - floors_.travelHeight(floor)));
  }
  return std::isfinite(best) ? best : floors_.options().floor_separation;
}

// A room in which the robot climbed stairwell_min_climb of a storey (on the stairs next to its floor) is a
// stairwell; a corridor where the stairs only begin is not. The climb is the height gained over one stretch of
// keyframes on the stairs (consecutive but for kStairGap) inside the room: a keyframe on a floor that odometry noise
// made look like a step off it stands alone at its floor's height and climbs nothing, whichever floor it is on.
void RoomLayer::classifyStairwells(const std::vector<Vector3>& positions) {
  struct Stretch {
    std::size_t last = 0;
    double low = 0, high = 0, climb = 0;
    bool open = false;
  };
  std::vector<std::vector<Vector2>> footprints;
  std::vector<double> heights, storeys;
  for (const MapRoom& r : rooms_) {
    footprints.push_back(scene_.footprint(r.key));
    heights.push_back(graph_.point3(r.key).z());
    storeys.push_back(storeyHeight(r.floor));
  }
  std::vector<Stretch> stretches(rooms_.size());
  for (std::size_t k = 0; k < positions.size(); ++k) {
    if (floors_.floorOf(k) >= 0) continue;
    const Vector3& p = positions[k];
    for (std::size_t i = 0; i < rooms_.size(); ++i) {
      if (std::abs(p.z() - heights[i]) > storeys[i] || !detail::insidePolygon(footprints[i], p.head<2>())) {
        continue;
      }
      Stretch& s = stretches[i];
      if (!s.open || k - s.last > kStairGap) s.low = s.high = p.z();
      s.low = std::min(s.low, p.z());
      s.high = std::max(s.high, p.z());
      s.climb = std::max(s.climb, s.high - s.low);
      s.last = k;
      s.open = true;
    }
  }
  for (std::size_t i = 0; i < rooms_.size(); ++i) {
    const MapRoom& r = rooms_[i];
    RoomNode room = scene_.get<RoomNode>(r.key);
    if (stretches[i].climb >= options_.stairwell_min_climb * storeys[i]) {
      room.kind = RoomKind::Stairwell;
    } else if (room.kind == RoomKind::Stairwell) {
      room.kind = r.corridor ? RoomKind::Corridor : RoomKind::Room;
    }
    scene_.setAttributes(r.key, room);
  }
}

void RoomLayer::inferUses() {
  for (const MapRoom& r : rooms_) {
    RoomNode room = scene_.get<RoomNode>(r.key);
    std::vector<std::string> classes;
    for (Key o : scene_.objectsIn(r.key)) classes.push_back(scene_.get<ObjectNode>(o).class_name);
    const std::optional<std::vector<Vector2>> fp = scene_.findFootprint(r.key);
    room.use = inferRoomUse(room.kind, fp ? detail::polygonArea(*fp) : 0.0, classes, options_.use);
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
