#include "strata/sim/world.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

#include "floor_plans.h"
#include "strata/core/angles.h"
#include "strata/core/errors.h"
#include "strata/sim/room_shape.h"

namespace strata::sim {
namespace {

constexpr double kEps = 1e-6;
constexpr double kStairLaneWidth = 1.2;
constexpr double kStairLanding = 1.3;
constexpr double kStepRise = 0.18;

std::string describe(const Rect& r) {
  std::ostringstream os;
  os << "[" << r.min_x << ", " << r.min_y << "] - [" << r.max_x << ", " << r.max_y << "]";
  return os.str();
}

bool interiorsOverlap(const Rect& a, const Rect& b) {
  return std::min(a.max_x, b.max_x) - std::max(a.min_x, b.min_x) > kEps &&
         std::min(a.max_y, b.max_y) - std::max(a.min_y, b.min_y) > kEps;
}

double stairwellLength(double floor_height) {
  const int steps = static_cast<int>(std::ceil(floor_height / kStepRise));
  return 2 * kStairLanding + steps * 0.28;
}

// Adds the stairwell's door on a floor: at the near (west) end on even floors, the far end on odd ones, into the
// room beside the stairwell's long side at that end.
void addStairDoor(const Rect& stairs, int floor, double door_width, std::vector<RoomSpec>& rooms,
                  std::vector<DoorSpec>& doors) {
  const std::string& stair_name = rooms.back().name;
  const double end_x = floor % 2 == 0 ? stairs.min_x + kStairLanding / 2 : stairs.max_x - kStairLanding / 2;
  for (const RoomSpec& r : rooms) {
    if (r.type == RoomType::Stairs) continue;
    const SharedSide w = sharedSide({stairs}, r.parts);
    if (w.exists && w.along_x && end_x - door_width / 2 >= w.begin && end_x + door_width / 2 <= w.end) {
      doors.push_back({r.name, stair_name, end_x - w.begin, door_width});
      return;
    }
  }
  throw InvalidArgument("building.stairs: on floor " + std::to_string(floor) +
                        " no room shares the stairwell's long wall at its " + (floor % 2 == 0 ? "west" : "east") +
                        " end, where the stairs arrive");
}

// Builds, per wall line, the pieces left after cutting the doors, as solids; and the lintels above doors. The rooms
// are all of one frame; the doors and openings of that frame cut their walls.
void addWalls(World& w, int floor, const std::vector<int>& room_ids) {
  if (room_ids.empty()) return;
  const int frame = w.rooms[room_ids.front()].frame;
  const FloorInfo& f = w.floors[floor];
  const double t = w.wall_thickness;
  // Lines keyed by (along_x, coordinate in mm); values are covered intervals.
  // The key rounds to mm to group edges; the exact coordinate of the line is kept beside it.
  std::map<std::pair<bool, long>, std::pair<double, std::vector<std::pair<double, double>>>> lines;
  auto add = [&](bool along_x, double c, double a, double b) {
    auto& line = lines[std::make_pair(along_x, std::lround(c * 1000))];
    if (line.second.empty()) line.first = c;
    line.second.push_back({a, b});
  };
  for (int id : room_ids) {
    for (const BoundaryEdge& e : w.rooms[id].boundary) add(e.along_x, e.coordinate, e.begin, e.end);
  }
  for (auto& [k, line] : lines) {
    const bool along_x = k.first;
    const double c = line.first;
    auto& intervals = line.second;
    std::sort(intervals.begin(), intervals.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& iv : intervals) {
      if (!merged.empty() && iv.first <= merged.back().second + kEps)
        merged.back().second = std::max(merged.back().second, iv.second);
      else merged.push_back(iv);
    }
    struct Gap {
      double begin, end;
      bool lintel;
      bool operator<(const Gap& o) const { return begin < o.begin; }
    };
    std::vector<Gap> gaps;
    auto cut = [&](int gap_frame, int gap_floor, bool gap_along_x, const Vector2& centre, double width, bool lintel) {
      if (gap_frame != frame || gap_floor != floor || gap_along_x != along_x) return;
      if (std::abs((along_x ? centre.y() : centre.x()) - c) > kEps) return;
      const double s = along_x ? centre.x() : centre.y();
      gaps.push_back({s - width / 2, s + width / 2, lintel});
    };
    for (const Door& d : w.doors) cut(d.frame, d.floor, d.wall_along_x, d.center, d.width, d.lintel);
    for (const WallOpening& o : w.openings) cut(o.frame, o.floor, o.wall_along_x, o.center, o.width, true);
    std::sort(gaps.begin(), gaps.end());
    // A wall box on this line from s0 to s1 along it, between heights z0 and z1.
    auto piece = [&](double s0, double s1, double z0, double z1) {
      if (s1 - s0 <= kEps || z1 - z0 <= kEps) return;
      Solid s;
      s.kind = SurfaceKind::Wall;
      s.floor = floor;
      s.box = along_x ? Box{{s0, c - t / 2, z0}, {s1, c + t / 2, z1}} : Box{{c - t / 2, s0, z0}, {c + t / 2, s1, z1}};
      s.frame = frame;
      w.solids.push_back(s);
    };
    for (const auto& [a, b] : merged) {
      // Pieces of [a, b] outside the gaps; ends that are not door jambs extend by t/2 to close the corners.
      double start = a - t / 2;
      for (const Gap& g : gaps) {
        if (g.end <= a || g.begin >= b) continue;
        piece(start, g.begin, f.elevation, f.ceiling_z);
        if (g.lintel) piece(g.begin, g.end, f.elevation + w.door_height, f.ceiling_z);
        start = g.end;
      }
      piece(start, b + t / 2, f.elevation, f.ceiling_z);
    }
  }
}

// The floor's rectangle minus a hole, as up to four rectangles.
std::vector<Rect> subtract(const Rect& outer, const Rect& hole) {
  if (!interiorsOverlap(outer, hole)) return {outer};
  std::vector<Rect> out;
  const Rect h{std::max(outer.min_x, hole.min_x), std::max(outer.min_y, hole.min_y), std::min(outer.max_x, hole.max_x),
               std::min(outer.max_y, hole.max_y)};
  if (h.min_y > outer.min_y + kEps) out.push_back({outer.min_x, outer.min_y, outer.max_x, h.min_y});
  if (outer.max_y > h.max_y + kEps) out.push_back({outer.min_x, h.max_y, outer.max_x, outer.max_y});
  if (h.min_x > outer.min_x + kEps) out.push_back({outer.min_x, h.min_y, h.min_x, h.max_y});
  if (outer.max_x > h.max_x + kEps) out.push_back({h.max_x, h.min_y, outer.max_x, h.max_y});
  return out;
}

void addSlab(World& w, int floor, const Rect& footprint, double z_top, const std::vector<Rect>& holes, int frame = 0) {
  std::vector<Rect> pieces{footprint};
  for (const Rect& hole : holes) {
    std::vector<Rect> next;
    for (const Rect& p : pieces) {
      for (const Rect& q : subtract(p, hole)) next.push_back(q);
    }
    pieces = next;
  }
  for (const Rect& p : pieces) {
    Solid s;
    s.kind = SurfaceKind::Floor;
    s.floor = floor;
    s.box = Box{{p.min_x, p.min_y, z_top - w.slab_thickness}, {p.max_x, p.max_y, z_top}};
    s.frame = frame;
    w.solids.push_back(s);
  }
}

// Flight k climbs from floor k to k + 1 in lane k % 2 of the stairwell: even flights go east, odd ones west.
void addStairs(World& w, int floor, int stairwell) {
  const Rect& r = w.rooms[stairwell].parts.front();
  const FloorInfo& f = w.floors[floor];
  const double t = w.wall_thickness;
  const int lane = floor % 2;
  const double y_lo = r.min_y + t / 2 + lane * kStairLaneWidth, y_hi = y_lo + kStairLaneWidth;
  const double x0 = r.min_x + kStairLanding, x1 = r.max_x - kStairLanding;
  const int steps = static_cast<int>(std::ceil(f.height / kStepRise));
  const double rise = f.height / steps, run = (x1 - x0) / steps;
  for (int s = 0; s < steps; ++s) {
    Solid step;
    step.kind = SurfaceKind::Stairs;
    step.floor = floor;
    const double a = lane == 0 ? x0 + s * run : x1 - (s + 1) * run;
    step.box = Box{{a, y_lo, f.elevation}, {a + run, y_hi, f.elevation + (s + 1) * rise}};
    if (s + 1 < steps) w.solids.push_back(step);  // the last step is the upper floor's landing
  }
  StairFlight flight;
  flight.floor = floor;
  flight.stairwell = stairwell;
  const double yc = 0.5 * (y_lo + y_hi);
  flight.start = lane == 0 ? Vector2(x0, yc) : Vector2(x1, yc);
  flight.end = lane == 0 ? Vector2(x1, yc) : Vector2(x0, yc);
  flight.width = kStairLaneWidth;
  w.flights.push_back(flight);
}

void validateRooms(const std::vector<RoomSpec>& rooms, int floor) {
  const std::string where = "floors[" + std::to_string(floor) + "].rooms";
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    outline(rooms[i].parts, where + ": room '" + rooms[i].name + "'");
    for (std::size_t j = i + 1; j < rooms.size(); ++j) {
      if (rooms[i].name == rooms[j].name)
        throw InvalidArgument(where + ": two rooms are named '" + rooms[i].name + "'");
      for (const Rect& a : rooms[i].parts) {
        for (const Rect& b : rooms[j].parts) {
          if (!interiorsOverlap(a, b)) continue;
          throw InvalidArgument(where + ": room '" + rooms[i].name + "' " + describe(a) + " overlaps room '" +
                                rooms[j].name + "' " + describe(b));
        }
      }
    }
  }
}

// Every room of a floor can be reached through doors from every other (the route visits them all).
void checkReachable(const World& w, int floor) {
  std::vector<int> rooms;
  for (const Room& r : w.rooms) {
    if (r.floor == floor) rooms.push_back(r.id);
  }
  const std::vector<std::vector<int>> doors = w.doorsOfRoom();
  std::vector<bool> reached(w.rooms.size(), false);
  std::vector<int> stack{rooms.front()};
  reached[rooms.front()] = true;
  while (!stack.empty()) {
    const int room = stack.back();
    stack.pop_back();
    for (int d : doors[room]) {
      const int next = w.doors[d].room_a == room ? w.doors[d].room_b : w.doors[d].room_a;
      if (!reached[next]) stack.push_back(next), reached[next] = true;
    }
  }
  for (int r : rooms) {
    if (!reached[r]) {
      throw InvalidArgument("floors[" + std::to_string(floor) + "]: room '" + w.rooms[r].name +
                            "' cannot be reached through any door from '" + w.rooms[rooms.front()].name + "'");
    }
  }
}

Door makeDoor(const DoorSpec& d, const std::map<std::string, int>& ids, const World& w, int floor, std::size_t index) {
  const std::string where = "floors[" + std::to_string(floor) + "].doors[" + std::to_string(index) + "]";
  for (const std::string& name : {d.room_a, d.room_b}) {
    if (!ids.count(name)) throw InvalidArgument(where + ".rooms: no room named '" + name + "' on this floor");
  }
  const int a = ids.at(d.room_a), b = ids.at(d.room_b);
  const SharedSide s = sharedSide(w.rooms[a].parts, w.rooms[b].parts);
  if (!s.exists) throw InvalidArgument(where + ": rooms '" + d.room_a + "' and '" + d.room_b + "' share no wall");
  const double usable = s.length() - 2 * w.wall_thickness;
  if (d.width > usable) {
    std::ostringstream os;
    os << where << ".width: " << d.width << " m is wider than the wall between '" << d.room_a << "' and '" << d.room_b
       << "' allows (" << usable << " m)";
    throw InvalidArgument(os.str());
  }
  const double at = d.at < 0 ? s.length() / 2 : d.at;
  if (at - d.width / 2 < w.wall_thickness - kEps || at + d.width / 2 > s.length() - w.wall_thickness + kEps) {
    throw InvalidArgument(where + ".at: the door does not fit in the wall at " + std::to_string(at) + " m");
  }
  Door door;
  door.floor = floor;
  door.room_a = a;
  door.room_b = b;
  door.wall_along_x = s.along_x;
  door.width = d.width;
  door.center = s.along_x ? Vector2(s.begin + at, s.coordinate) : Vector2(s.coordinate, s.begin + at);
  return door;
}

// One gt plane per distinct (frame, floor, orientation, offset); rooms record the planes of their faces.
void addPlanes(World& w) {
  std::map<std::tuple<int, int, int, long>, int> index;  // (frame, floor, axis*2+sign, offset in mm)
  auto plane = [&](int floor, SurfaceKind kind, int axis, int sign, double offset, int frame = 0) {
    const auto k = std::make_tuple(frame, floor, axis * 2 + (sign > 0), std::lround(offset * 1000));
    auto it = index.find(k);
    if (it != index.end()) return it->second;
    Vector3 n = Vector3::Zero();
    n[axis] = sign;
    PlaneInfo p;
    p.id = static_cast<int>(w.planes.size());
    p.floor = floor;
    p.kind = kind;
    p.frame = frame;
    p.plane = Plane3(n, -sign * offset).transformedBy(w.frames[frame].pose());
    w.planes.push_back(p);
    index.emplace(k, p.id);
    return p.id;
  };
  const double h = w.wall_thickness / 2;
  for (Room& r : w.rooms) {
    r.walls.clear();
    for (const BoundaryEdge& e : r.boundary) {
      r.walls.push_back(
          plane(r.floor, SurfaceKind::Wall, e.along_x ? 1 : 0, e.inward, e.coordinate + e.inward * h, r.frame));
    }
    for (int id : r.walls) w.planes[id].rooms.push_back(r.id);
  }
  for (const FloorInfo& f : w.floors) {
    plane(f.index, SurfaceKind::Floor, 2, +1, f.elevation);
    plane(f.index, SurfaceKind::Ceiling, 2, -1, f.ceiling_z);
  }
}

// ---------------------------------------------------------------- the wing
// The wing's plan in its own frame: its corridor along x from 0 to length (y from 0 to the corridor's width), its
// rooms in one row beside it (above for a positive angle, below for a negative one, so that they swing away from
// the building), and the passage that continues the corridor from its east end into the building.
struct WingPlan {
  Frame frame;
  double building_x = 0;  // the building's west wall line, which the passage crosses
  Vector2 door_at;        // where the passage opens into the building's room (wing frame)
  WallOpening opening;    // the gap in the building's west wall (building frame)
  Rect passage;           // wing frame
};

WingPlan planWing(const WingSpec& spec, double west_x, double attach_y, double t) {
  const double phi = deg2rad(spec.angle_deg), c = std::cos(phi), s = std::abs(std::sin(phi));
  const double mid = spec.corridor_width / 2, half = spec.passage_width / 2;
  // The wing's nearer corner stays 0.3 m clear of the building's outer face; the passage runs on past the wall's
  // inner face, so that no corner of it is left outside.
  const double gap = std::max(1.0, (s * (mid + t / 2) + t / 2 + 0.3) / c);
  const double reach = half * s / c + t / (2 * c) + 0.05;
  WingPlan w;
  w.building_x = west_x;
  w.frame.yaw = phi;
  const Vector2 crossing_wing(spec.length + gap, mid), crossing(west_x, attach_y);
  w.frame.origin = crossing - w.frame.rotate(crossing_wing);
  w.passage = {spec.length, mid - half, spec.length + gap + reach, mid + half};
  w.door_at = Vector2(w.passage.max_x, mid);
  w.opening.center = crossing;
  w.opening.wall_along_x = false;
  w.opening.width = spec.passage_width / c + t * s / c + 0.1;
  return w;
}

// The wing's rooms on one floor: the corridor (with the passage as a part of it) and the row of rooms, each with a
// door to the corridor, neighbours sometimes joined.
FloorLayout wingLayout(const WingSpec& spec, const WingPlan& plan, int floor, double door_width, Rng& rng) {
  const std::string prefix = "f" + std::to_string(floor) + ".wing.";
  FloorLayout out;
  const double below = spec.angle_deg > 0 ? spec.corridor_width : -spec.depth;
  out.rooms.push_back(
      {prefix + "corridor", RoomType::Corridor, {{0, 0, spec.length, spec.corridor_width}, plan.passage}});
  std::vector<double> widths;
  double total = 0;
  for (int i = 0; i < spec.rooms; ++i) total += widths.emplace_back(rng.uniform(0.8, 1.2));
  double x = 0;
  const double margin = door_width / 2 + 0.3;
  for (int i = 0; i < spec.rooms; ++i) {
    const double w = spec.length * widths[i] / total;
    const std::string name = prefix + "r" + std::to_string(i);
    out.rooms.push_back({name, RoomType::Room, {{x, below, x + w, below + spec.depth}}});
    if (w < 2 * margin) throw InvalidArgument("building.wing: its rooms are too narrow for a door");
    out.doors.push_back({name, prefix + "corridor", rng.uniform(margin, w - margin), door_width});
    if (i > 0 && rng.uniform() < spec.inner_door_probability && spec.depth >= 2 * margin) {
      out.doors.push_back(
          {prefix + "r" + std::to_string(i - 1), name, rng.uniform(margin, spec.depth - margin), door_width});
    }
    x += w;
  }
  return out;
}

// The building's rooms with a west wall on the line x = west_x that holds [lo, hi]: the room whose wall it is.
int roomWithWestWall(const World& w, const std::vector<int>& rooms, double west_x, double lo, double hi) {
  for (int id : rooms) {
    if (w.rooms[id].type == RoomType::Stairs) continue;
    for (const BoundaryEdge& e : w.rooms[id].boundary) {
      if (!e.along_x && e.inward > 0 && std::abs(e.coordinate - west_x) < kEps && e.begin <= lo && e.end >= hi) {
        return id;
      }
    }
  }
  return -1;
}

// The wing's walls stop at the building's west wall line: the passage's side walls run into it, not through it.
void clipWingWalls(World& w, std::size_t first_solid, const WingPlan& plan) {
  const double c = std::cos(plan.frame.yaw), s = std::sin(plan.frame.yaw);
  // x in the building = origin.x + c x' - s y' (x', y' in the wing's frame), kept at most building_x.
  const double limit = plan.building_x - plan.frame.origin.x();
  std::vector<Solid> kept(w.solids.begin(), w.solids.begin() + static_cast<std::ptrdiff_t>(first_solid));
  for (std::size_t i = first_solid; i < w.solids.size(); ++i) {
    Solid solid = w.solids[i];
    Box& b = solid.box;
    const Vector3 size = b.size(), centre = b.center();
    if (size.x() >= size.y()) {  // along x': x_b grows with x' (c > 0)
      b.max.x() = std::min(b.max.x(), (limit + s * centre.y()) / c);
      if (b.max.x() - b.min.x() <= kEps) continue;
    } else if (std::abs(s) > kEps) {  // along y': x_b grows with y' when s < 0
      const double at = (c * centre.x() - limit) / s;
      if (s < 0) b.max.y() = std::min(b.max.y(), at);
      else b.min.y() = std::max(b.min.y(), at);
      if (b.max.y() - b.min.y() <= kEps) continue;
    }
    kept.push_back(solid);
  }
  w.solids = kept;
}

// The wing's frame, from the plans of all floors: it joins the building at the middle of the longest stretch of the
// west wall that is one room's wall on every floor.
WingPlan placeWing(const WingSpec& spec, const std::vector<FloorLayout>& layouts, double t) {
  double west_x = 1e300;
  for (const FloorLayout& l : layouts) {
    for (const RoomSpec& r : l.rooms) west_x = std::min(west_x, bounds(r.parts).min_x);
  }
  std::vector<std::pair<double, double>> common{{-1e300, 1e300}};
  for (const FloorLayout& l : layouts) {
    std::vector<std::pair<double, double>> next;
    for (const RoomSpec& r : l.rooms) {
      if (r.type == RoomType::Stairs) continue;
      for (const BoundaryEdge& e : boundaryEdges(r.parts)) {
        if (e.along_x || e.inward < 0 || std::abs(e.coordinate - west_x) > kEps) continue;
        for (const auto& [lo, hi] : common) {
          if (std::min(hi, e.end) > std::max(lo, e.begin)) next.push_back({std::max(lo, e.begin), std::min(hi, e.end)});
        }
      }
    }
    common = next;
  }
  const auto longest = std::max_element(common.begin(), common.end(), [](const auto& a, const auto& b) {
    return a.second - a.first < b.second - b.first;
  });
  if (longest == common.end()) throw InvalidArgument("building.wing: no floor has a west wall to join it to");
  WingPlan plan = planWing(spec, west_x, 0.5 * (longest->first + longest->second), t);
  if (plan.opening.width + 2 * t > longest->second - longest->first) {
    std::ostringstream os;
    os << "building.wing: its passage needs " << plan.opening.width + 2 * t
       << " m of one room's west wall on every floor; the longest stretch is " << longest->second - longest->first
       << " m (narrow the passage or turn the wing less)";
    throw InvalidArgument(os.str());
  }
  return plan;
}

// A floor's rooms and their doors into the world, in one frame; returns their ids.
std::vector<int> addRooms(World& w, int floor, const FloorLayout& layout, int frame) {
  std::map<std::string, int> ids;
  std::vector<int> out;
  for (const RoomSpec& spec : layout.rooms) {
    Room r;
    r.id = static_cast<int>(w.rooms.size());
    r.name = spec.name;
    r.type = spec.type;
    if (r.type != RoomType::Room) r.use = r.type == RoomType::Corridor ? RoomUse::Corridor : RoomUse::Stairwell;
    r.floor = floor;
    r.frame = frame;
    r.parts = spec.parts;
    r.boundary = boundaryEdges(r.parts);
    ids[r.name] = r.id;
    out.push_back(r.id);
    w.rooms.push_back(r);
  }
  for (std::size_t i = 0; i < layout.doors.size(); ++i) {
    Door d = makeDoor(layout.doors[i], ids, w, floor, i);
    d.frame = frame;
    w.doors.push_back(d);
  }
  return out;
}

// The wing's rooms on a floor, its walls, and the passage into the building's room at the joint.
void addWing(World& w, int floor, const WingSpec& spec, const WingPlan& plan, const std::vector<int>& building_rooms,
             double door_width, Rng& rng) {
  const double t = w.wall_thickness, half = plan.opening.width / 2;
  const int joint = roomWithWestWall(w, building_rooms, plan.building_x, plan.opening.center.y() - half - t,
                                     plan.opening.center.y() + half + t);
  if (joint < 0) throw InvalidArgument("building.wing: no room on floor " + std::to_string(floor) + " to join it to");
  const FloorLayout layout = wingLayout(spec, plan, floor, door_width, rng);
  validateRooms(layout.rooms, floor);
  const std::vector<int> rooms = addRooms(w, floor, layout, 1);
  Door passage;
  passage.floor = floor;
  passage.room_a = rooms.front();  // the wing's corridor
  passage.room_b = joint;
  passage.frame = 1;
  passage.center = plan.door_at;
  passage.wall_along_x = false;
  passage.width = spec.passage_width;
  passage.lintel = false;
  w.doors.push_back(passage);
  WallOpening opening = plan.opening;
  opening.floor = floor;
  w.openings.push_back(opening);
  const std::size_t first = w.solids.size();
  addWalls(w, floor, rooms);
  clipWingWalls(w, first, plan);
}

// The wing's floors and roof: its rooms' block and its passage, in its frame.
void addWingSlabs(World& w, const WingSpec& spec, const WingPlan& plan) {
  const double t = w.wall_thickness;
  const double low = spec.angle_deg > 0 ? 0 : -spec.depth;
  const double high = spec.angle_deg > 0 ? spec.corridor_width + spec.depth : spec.corridor_width;
  const Rect block{-t / 2, low - t / 2, spec.length + t / 2, high + t / 2};
  const Rect passage{plan.passage.min_x, plan.passage.min_y - t / 2, plan.passage.max_x, plan.passage.max_y + t / 2};
  for (const FloorInfo& f : w.floors) {
    for (const Rect& r : {block, passage}) addSlab(w, f.index, r, f.elevation, {}, 1);
  }
  for (const Rect& r : {block, passage}) {
    addSlab(w, static_cast<int>(w.floors.size()) - 1, r, w.floors.back().ceiling_z + w.slab_thickness, {}, 1);
    w.solids.back().kind = SurfaceKind::Ceiling;
  }
}

}  // namespace

Vector2 Frame::rotate(const Vector2& v) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vector2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}
Vector2 Frame::toBuilding(const Vector2& p) const { return origin + rotate(p); }
Vector2 Frame::fromBuilding(const Vector2& p) const {
  const Vector2 d = p - origin;
  const double c = std::cos(yaw), s = std::sin(yaw);
  return Vector2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}
Vector3 Frame::toBuilding(const Vector3& p) const {
  const Vector2 q = toBuilding(Vector2(p.head<2>()));
  return Vector3(q.x(), q.y(), p.z());
}
Vector3 Frame::fromBuilding(const Vector3& p) const {
  const Vector2 q = fromBuilding(Vector2(p.head<2>()));
  return Vector3(q.x(), q.y(), p.z());
}
SE3 Frame::pose() const { return SE3(SO3::exp(Vector3(0, 0, yaw)), Vector3(origin.x(), origin.y(), 0)); }

const std::vector<std::string>& classNames() {
  static const std::vector<std::string> names{"chair", "table", "sofa", "bed", "monitor", "plant", "cabinet", "person"};
  return names;
}

const char* toString(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::Floor: return "floor";
    case SurfaceKind::Ceiling: return "ceiling";
    case SurfaceKind::Object: return "object";
    case SurfaceKind::Person: return "person";
    case SurfaceKind::Stairs: return "stairs";
    case SurfaceKind::Wall: break;
  }
  return "wall";
}

const char* toString(RoomUse use) {
  switch (use) {
    case RoomUse::Meeting: return "meeting";
    case RoomUse::Lounge: return "lounge";
    case RoomUse::Bedroom: return "bedroom";
    case RoomUse::Storage: return "storage";
    case RoomUse::Corridor: return "corridor";
    case RoomUse::Stairwell: return "stairwell";
    case RoomUse::Office: break;
  }
  return "office";
}

Vector2 Person::positionAt(double t) const {
  if (!legs.empty()) {
    const PersonLeg& l = legAt(legs, t);
    const double span = l.t1 - l.t0;
    const double f = span > 0 ? std::clamp((t - l.t0) / span, 0.0, 1.0) : 1.0;
    return l.from + f * (l.to - l.from);
  }
  // Ping-pong along the polyline: position s in [0, 2L).
  double length = 0;
  for (std::size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  if (length <= 0) return path.front();
  double s = std::fmod(phase + speed * t, 2 * length);
  if (s > length) s = 2 * length - s;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double seg = (path[i] - path[i - 1]).norm();
    if (s <= seg || i + 1 == path.size())
      return path[i - 1] + (path[i] - path[i - 1]) * (seg > 0 ? std::min(s / seg, 1.0) : 0.0);
    s -= seg;
  }
  return path.back();
}

bool Person::movingAt(double t) const {
  return legs.empty() ? speed > 0 && path.size() > 1 : sim::movingAt(legs, t);
}

Box Person::boxAt(double t, double floor_z) const {
  const Vector2 p = positionAt(t);
  const Vector3 half(size.x() / 2, size.y() / 2, 0);
  return Box{Vector3(p.x(), p.y(), floor_z) - half, Vector3(p.x(), p.y(), floor_z + size.z()) + half};
}

int World::stairwell(int floor) const {
  for (const Room& r : rooms) {
    if (r.floor == floor && r.type == RoomType::Stairs) return r.id;
  }
  return -1;
}

std::vector<std::vector<int>> World::doorsOfRoom() const {
  std::vector<std::vector<int>> out(rooms.size());
  for (std::size_t d = 0; d < doors.size(); ++d) {
    out[doors[d].room_a].push_back(static_cast<int>(d));
    out[doors[d].room_b].push_back(static_cast<int>(d));
  }
  return out;
}

World buildWorld(const SceneDescription& scene, Rng& rng) {
  World w;
  w.name = scene.name;
  const BuildingSpec& b = scene.building;
  w.T_world_building = SE3(SO3::exp(Vector3(0, 0, deg2rad(b.yaw_deg))), Vector3(b.origin[0], b.origin[1], b.origin[2]));
  w.wall_thickness = b.wall_thickness;
  w.slab_thickness = b.slab_thickness;
  w.door_height = b.door_height;
  const int floors = static_cast<int>(scene.floors.size());
  double z = 0;
  for (int k = 0; k < floors; ++k) {
    const FloorSpec& f = scene.floors[k];
    if (f.height < b.door_height + b.slab_thickness) {
      throw InvalidArgument("floors[" + std::to_string(k) + "].height: " + std::to_string(f.height) +
                            " m leaves no room for doors of " + std::to_string(b.door_height) + " m under a slab");
    }
    w.floors.push_back({k, z, f.height, z + f.height - b.slab_thickness});
    z += f.height;
  }
  const bool multi = floors > 1;
  const double stair_length = stairwellLength(scene.floors.front().height);
  // Every floor's plan first (the draws in the order they always had), then the wing that must fit them all.
  std::vector<FloorLayout> layouts;
  for (int k = 0; k < floors; ++k) {
    const FloorSpec& f = scene.floors[k];
    FloorLayout& layout = layouts.emplace_back();
    if (f.generate) {
      layout = generateFloor(*f.generate, {k, multi, stair_length, b.wall_thickness, b.default_door_width}, rng);
    } else {
      layout.rooms = f.rooms;
      layout.doors = f.doors;
      if (multi) {
        if (!b.stairs)
          throw InvalidArgument("building.stairs: a building of several floors with explicit rooms needs a stairwell");
        layout.rooms.push_back({"f" + std::to_string(k) + ".stairs", RoomType::Stairs, {*b.stairs}});
      }
    }
    validateRooms(layout.rooms, k);
  }
  std::optional<WingPlan> wing;
  if (b.wing) wing = placeWing(*b.wing, layouts, b.wall_thickness);
  if (wing) w.frames.push_back(wing->frame);
  Rect footprint{1e300, 1e300, -1e300, -1e300};
  std::optional<Rect> stairs_rect;
  for (int k = 0; k < floors; ++k) {
    FloorLayout& layout = layouts[k];
    if (multi) {
      const Rect& s = layout.rooms.back().parts.front();
      if (stairs_rect &&
          (std::abs(s.min_x - stairs_rect->min_x) > kEps || std::abs(s.max_x - stairs_rect->max_x) > kEps ||
           std::abs(s.min_y - stairs_rect->min_y) > kEps)) {
        throw InvalidArgument("floors[" + std::to_string(k) + "]: the stairwell must stand on the one below it");
      }
      if (s.width() < stair_length - kEps || s.depth() < 2 * kStairLaneWidth + b.wall_thickness) {
        throw InvalidArgument("building.stairs: the stairwell " + describe(s) + " must be at least " +
                              std::to_string(stair_length) + " m long and " +
                              std::to_string(2 * kStairLaneWidth + b.wall_thickness) + " m deep");
      }
      stairs_rect = s;
      addStairDoor(s, k, b.default_door_width, layout.rooms, layout.doors);
    }
    const std::vector<int> floor_rooms = addRooms(w, k, layout, 0);
    for (int id : floor_rooms) footprint = bounds({footprint, bounds(w.rooms[id].parts)});
    if (wing) addWing(w, k, *b.wing, *wing, floor_rooms, b.default_door_width, rng);
    checkReachable(w, k);
    addWalls(w, k, floor_rooms);
  }
  const double t = b.wall_thickness;
  const Rect slab{footprint.min_x - t / 2, footprint.min_y - t / 2, footprint.max_x + t / 2, footprint.max_y + t / 2};
  for (int k = 0; k < floors; ++k) {
    std::vector<Rect> holes;
    if (k > 0 && stairs_rect) {
      holes.push_back({stairs_rect->min_x + kStairLanding, stairs_rect->min_y, stairs_rect->max_x - kStairLanding,
                       stairs_rect->max_y});
    }
    addSlab(w, k, slab, w.floors[k].elevation, holes);
  }
  addSlab(w, floors - 1, slab, w.floors.back().ceiling_z + b.slab_thickness, {});
  w.solids.back().kind = SurfaceKind::Ceiling;  // the roof
  if (wing) addWingSlabs(w, *b.wing, *wing);
  for (int k = 0; k + 1 < floors; ++k) addStairs(w, k, w.stairwell(k));
  addPlanes(w);
  return w;
}

}  // namespace strata::sim
