#include "strata/sim/trajectory.h"

#include "strata/core/angles.h"
#include "strata/core/pose2.h"

#include <algorithm>
#include <cmath>
#include <deque>

namespace strata::sim {
namespace {

constexpr double kDoorApproach = 0.8;  // waypoints this far inside a room from its doors

Vector2 centre(const Rect& r) { return Vector2(0.5 * (r.min_x + r.max_x), 0.5 * (r.min_y + r.max_y)); }

class RoutePlanner {
 public:
  RoutePlanner(const World& w, const TrajectorySpec& spec, Rng& rng)
      : w_(w), spec_(spec), rng_(rng), doors_of_(w.doorsOfRoom()), visited_(w.rooms.size(), false) {}

  std::vector<Waypoint> plan() {
    const int floors = static_cast<int>(w_.floors.size());
    int room = startRoom(0);
    go(point(0, inBuilding(room, centre(w_.rooms[room].parts.front()))), 0);
    for (int k = 0; k < floors; ++k) {
      visit(room);
      for (int r = 0; r < spec_.revisits; ++r) {
        const int target = randomRoom(k);
        if (target < 0) break;
        room = travel(room, target);
        tour(target);
      }
      if (k + 1 < floors) room = climb(room, k);
    }
    return route_;
  }

 private:
  int startRoom(int floor) const {
    for (const Room& r : w_.rooms) {
      if (r.floor == floor && r.type == RoomType::Corridor) return r.id;
    }
    for (const Room& r : w_.rooms) {
      if (r.floor == floor && r.type == RoomType::Room) return r.id;
    }
    return 0;
  }

  // Between a room's frame and the building's (the route is in the building's).
  Vector2 inBuilding(int room, const Vector2& p) const { return w_.frames[w_.rooms[room].frame].toBuilding(p); }
  Vector2 inRoom(int room, const Vector2& p) const { return w_.frames[w_.rooms[room].frame].fromBuilding(p); }
  Vector2 centreOf(const Door& d) const { return w_.frames[d.frame].toBuilding(d.center); }

  Vector3 point(int floor, const Vector2& xy) const {
    return Vector3(xy.x(), xy.y(), w_.floors[floor].elevation + spec_.sensor_height);
  }

  void go(const Vector3& p, int floor) {
    if (!route_.empty() && (route_.back().position - p).norm() < 1e-9) return;
    route_.push_back({p, floor});
  }

  // A point kDoorApproach inside `room` in front of the door (building frame).
  Vector2 approach(const Door& d, int room) const {
    const Vector2 normal = w_.frames[d.frame].rotate(d.wall_along_x ? Vector2(0, 1) : Vector2(1, 0));
    const Vector2 c = centreOf(d), a = c + kDoorApproach * normal, b = c - kDoorApproach * normal;
    return contains(w_.rooms[room].parts, inRoom(room, a)) ? a : b;
  }

  int other(const Door& d, int room) const { return d.room_a == room ? d.room_b : d.room_a; }

  // Within a room to p (building frame): straight when both lie in one part of it, else through the middles of the
  // sides its parts share (each part is convex, so every leg stays inside the room).
  void walkTo(int room, const Vector2& p) {
    const Room& r = w_.rooms[room];
    const int from = route_.empty() ? -1 : partAt(r.parts, inRoom(room, route_.back().position.head<2>()));
    const int to = partAt(r.parts, inRoom(room, p));
    if (r.parts.size() > 1 && from >= 0 && to >= 0 && from != to) {
      std::vector<int> via(r.parts.size(), -1);
      std::deque<int> queue{from};
      via[from] = from;
      while (!queue.empty() && via[to] < 0) {
        const int i = queue.front();
        queue.pop_front();
        for (std::size_t j = 0; j < r.parts.size(); ++j) {
          if (via[j] < 0 && sharedSide(r.parts[i], r.parts[j]).exists) via[j] = i, queue.push_back(static_cast<int>(j));
        }
      }
      std::vector<Vector2> legs;
      for (int j = to; j != from; j = via[j]) {
        const SharedSide s = sharedSide(r.parts[via[j]], r.parts[j]);
        const double m = 0.5 * (s.begin + s.end);
        legs.push_back(s.along_x ? Vector2(m, s.coordinate) : Vector2(s.coordinate, m));
      }
      for (auto it = legs.rbegin(); it != legs.rend(); ++it) go(point(r.floor, inBuilding(room, *it)), r.floor);
    }
    go(point(r.floor, p), r.floor);
  }

  void pass(int door, int from) {
    const Door& d = w_.doors[door];
    walkTo(from, approach(d, from));
    go(point(d.floor, centreOf(d)), d.floor);
    go(point(d.floor, approach(d, other(d, from))), d.floor);
  }

  // Into the middle of each of the room's parts and once around it.
  void tour(int room) {
    const Room& r = w_.rooms[room];
    if (r.type != RoomType::Room) return;
    for (const Rect& part : r.parts) {
      const Vector2 c = centre(part);
      const double radius = std::max(0.4, 0.5 * std::min(part.width(), part.depth()) - 1.3);
      walkTo(room, inBuilding(room, c));
      const double start = rng_.uniform(0, 2 * M_PI);
      const double direction = rng_.uniform() < 0.5 ? 1.0 : -1.0;
      for (int i = 0; i <= 8; ++i) {
        const double a = start + direction * 2 * M_PI * i / 8;
        go(point(r.floor, inBuilding(room, c + radius * Vector2(std::cos(a), std::sin(a)))), r.floor);
      }
      go(point(r.floor, inBuilding(room, c)), r.floor);
    }
  }

  std::vector<int> sortedDoors(int room) const {
    std::vector<int> doors = doors_of_[room];
    std::sort(doors.begin(), doors.end(), [&](int a, int b) {
      const Vector2 pa = centreOf(w_.doors[a]), pb = centreOf(w_.doors[b]);
      return pa.x() != pb.x() ? pa.x() < pb.x() : pa.y() < pb.y();
    });
    return doors;
  }

  void visit(int room) {
    visited_[room] = true;
    tour(room);
    for (int door : sortedDoors(room)) {
      const int next = other(w_.doors[door], room);
      if (visited_[next] || w_.rooms[next].type == RoomType::Stairs) continue;
      pass(door, room);
      visit(next);
      pass(door, next);
    }
  }

  int randomRoom(int floor) {
    std::vector<int> candidates;
    for (const Room& r : w_.rooms) {
      if (r.floor == floor && r.type == RoomType::Room) candidates.push_back(r.id);
    }
    if (candidates.empty()) return -1;
    return candidates[rng_.index(candidates.size())];
  }

  // Shortest door path (breadth first) from one room to another, driven; returns the room reached.
  int travel(int from, int to) {
    std::vector<int> via(w_.rooms.size(), -2);
    std::deque<int> queue{from};
    via[from] = -1;
    while (!queue.empty() && via[to] == -2) {
      const int room = queue.front();
      queue.pop_front();
      for (int door : sortedDoors(room)) {
        const int next = other(w_.doors[door], room);
        if (via[next] != -2) continue;
        via[next] = door;
        queue.push_back(next);
      }
    }
    if (via[to] == -2) return from;  // unreachable: stay (the world validator keeps floors connected)
    std::vector<int> doors;
    for (int room = to; room != from; room = other(w_.doors[via[room]], room)) doors.push_back(via[room]);
    int room = from;
    for (auto it = doors.rbegin(); it != doors.rend(); ++it) {
      pass(*it, room);
      room = other(w_.doors[*it], room);
    }
    return room;
  }

  // To the stairwell, up its flight, into the upper floor's stairwell; returns that room.
  int climb(int room, int floor) {
    const int stairs = w_.stairwell(floor);
    travel(room, stairs);
    for (const StairFlight& f : w_.flights) {
      if (f.floor != floor) continue;
      go(point(floor, f.start), floor);
      go(point(floor + 1, f.end), floor + 1);
    }
    return w_.stairwell(floor + 1);
  }

  const World& w_;
  const TrajectorySpec& spec_;
  Rng& rng_;
  std::vector<std::vector<int>> doors_of_;
  std::vector<bool> visited_;
  std::vector<Waypoint> route_;
};

int floorAt(const World& w, double foot_z) {
  int floor = 0;
  for (const FloorInfo& f : w.floors) {
    if (foot_z >= f.elevation - 0.05) floor = f.index;
  }
  return floor;
}

}  // namespace

int roomAt(const World& world, int floor, const Vector2& p) {
  for (const Room& r : world.rooms) {
    if (r.floor == floor && contains(r.parts, world.frames[r.frame].fromBuilding(p))) return r.id;
  }
  return -1;
}

std::vector<Waypoint> planRoute(const World& world, const TrajectorySpec& spec, Rng& rng) {
  return RoutePlanner(world, spec, rng).plan();
}

std::vector<Keyframe> sampleKeyframes(const World& world, const std::vector<Waypoint>& route,
                                      const TrajectorySpec& spec) {
  std::vector<Keyframe> out;
  if (route.empty()) return out;
  const double max_turn = deg2rad(spec.keyframe_angle_deg), omega = deg2rad(spec.angular_speed_deg);
  double time = 0, heading = 0;
  if (route.size() > 1) {
    const Vector3 d = route[1].position - route[0].position;
    heading = std::atan2(d.y(), d.x());
  }
  auto emit = [&](const Vector3& p) {
    Keyframe k;
    k.time = time;
    k.pose = SE3(SO3::exp(Vector3(0, 0, heading)), p);
    k.floor = floorAt(world, p.z() - spec.sensor_height);
    k.room = roomAt(world, k.floor, p.head<2>());
    out.push_back(k);
  };
  emit(route[0].position);
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Vector3 a = route[i - 1].position, b = route[i].position;
    const Vector3 d = b - a;
    if (d.head<2>().norm() > 1e-9) {
      const double turn = wrapAngle(std::atan2(d.y(), d.x()) - heading);
      const int steps = static_cast<int>(std::ceil(std::abs(turn) / max_turn - 1e-9));
      for (int s = 1; s <= steps; ++s) {
        heading = wrapAngle(heading + turn / steps);
        time += std::abs(turn) / steps / omega;
        emit(a);
      }
    }
    const double length = d.norm();
    const int steps = static_cast<int>(std::ceil(length / spec.keyframe_distance - 1e-9));
    for (int s = 1; s <= steps; ++s) {
      time += length / steps / spec.speed;
      emit(a + d * (static_cast<double>(s) / steps));
    }
  }
  return out;
}

}  // namespace strata::sim
