#include "floor_plans.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "strata/core/errors.h"
#include "strata/sim/room_shape.h"

namespace strata::sim {
namespace {

constexpr double kEps = 1e-6;
constexpr double kDoorClearance = 0.2;           // [m] between a door's jamb and the wall's end, beyond the wall
constexpr double kHallArea[2] = {80, 300};       // [m^2]
constexpr double kClosetWidth[2] = {1.6, 1.95};  // [m] along the back wall (room for a door)
constexpr double kClosetDepth[2] = {1.5, 2.0};   // [m] into the room: under 4 m^2 in all
constexpr double kClosetRoomMinWidth = 3.6;      // [m] a room narrower keeps its shape
constexpr double kClosetRoomMinDepth = 3.5;      // [m]
constexpr double kUShapeSideWidth = 1.6;         // [m] the room's arms either side of a middle closet
constexpr double kTurnPosition[2] = {0.3, 0.6};  // where a turning corridor turns, as a fraction of the length

// Widths of n rooms filling `length`, each within [lo, hi].
std::vector<double> partition(double length, int n, double lo, double hi, Rng& rng, const std::string& where) {
  if (n == 0) return {};
  if (n * lo > length + kEps || n * hi < length - kEps) {
    std::ostringstream why;
    why << std::setprecision(6) << where << ": " << n << " rooms " << lo << "-" << hi << " m wide cannot fill "
        << length << " m";
    throw InvalidArgument(why.str());
  }
  for (int attempt = 0; attempt < 1000; ++attempt) {
    std::vector<double> w(n);
    double sum = 0;
    for (double& x : w) sum += (x = rng.uniform(lo, hi));
    bool ok = true;
    for (double& x : w) {
      x *= length / sum;
      ok = ok && x >= lo - kEps && x <= hi + kEps;
    }
    if (ok) return w;
  }
  std::vector<double> even(n, length / n);  // the bounds admit it (checked above)
  return even;
}

// The double-loaded corridor, drawn in the order it always was (so that scenes keep their buildings).
FloorLayout corridorFloor(const LayoutSpec& l, const FloorPlanContext& c, Rng& rng) {
  FloorLayout out;
  const std::string prefix = "f" + std::to_string(c.floor) + ".";
  const std::string where = "floors[" + std::to_string(c.floor) + "].generate";
  const double y0 = l.depth[0], y1 = l.depth[0] + l.corridor_width, y2 = y1 + l.depth[1];
  out.rooms.push_back({prefix + "corridor", RoomType::Corridor, {{0, y0, l.length, y1}}});
  int number = 1;
  for (int side = 0; side < 2; ++side) {
    const double usable = l.length - (side == 1 && c.with_stairs ? c.stair_length : 0.0);
    if (usable <= 0) throw InvalidArgument(where + ": the building is too short for its stairwell");
    const auto widths = partition(usable, l.rooms[side], l.room_width[0], l.room_width[1], rng, where);
    double x = 0;
    std::string previous;
    for (double w : widths) {
      const Rect r = side == 0 ? Rect{x, 0, x + w, y0} : Rect{x, y1, x + w, y2};
      const std::string name = prefix + "r" + std::to_string(number++);
      out.rooms.push_back({name, RoomType::Room, {r}});
      const double margin = c.door_width / 2 + c.wall + kDoorClearance;
      if (w < 2 * margin) throw InvalidArgument(where + ": room " + name + " is too narrow for a door");
      out.doors.push_back({name, prefix + "corridor", rng.uniform(margin, w - margin), c.door_width});
      const double depth = side == 0 ? y0 : l.depth[1];
      if (!previous.empty() && rng.uniform() < l.inner_door_probability && depth > 2 * margin) {
        out.doors.push_back({previous, name, rng.uniform(margin, depth - margin), c.door_width});
      }
      previous = name;
      x += w;
    }
  }
  return out;
}

// Builds the other styles: rooms as rows of rectangles, doors placed on the walls the rooms really share.
class FloorPlanner {
 public:
  FloorPlanner(const LayoutSpec& spec, const FloorPlanContext& context, Rng& rng)
      : l_(spec),
        c_(context),
        rng_(rng),
        prefix_("f" + std::to_string(context.floor) + "."),
        where_("floors[" + std::to_string(context.floor) + "].generate"),
        y0_(spec.depth[0]),
        y1_(spec.depth[0] + spec.corridor_width),
        y2_(y1_ + spec.depth[1]),
        east_(spec.length - (context.with_stairs ? context.stair_length : 0.0)) {
    if (east_ <= 0) throw InvalidArgument(where_ + ": the building is too short for its stairwell");
  }

  FloorLayout plan(LayoutStyle style) {
    switch (style) {
      case LayoutStyle::Suites: suites(); break;
      case LayoutStyle::Enfilade: enfilade(); break;
      case LayoutStyle::Hall: hall(); break;
      case LayoutStyle::Turning: turning(); break;
      case LayoutStyle::Corridor:
      case LayoutStyle::Mixed: throw InvalidArgument(where_ + ": no plan for this style");  // handled by the caller
    }
    return out_;
  }

 private:
  double margin() const { return c_.door_width / 2 + c_.wall + kDoorClearance; }

  int add(const std::string& kind, RoomType type, std::vector<Rect> parts) {
    out_.rooms.push_back({prefix_ + kind + std::to_string(++number_), type, std::move(parts)});
    return static_cast<int>(out_.rooms.size()) - 1;
  }

  // A door on the wall rooms a and b share, somewhere clear of its ends; false (or a throw, when required) when
  // they share no wall wide enough.
  bool connect(int a, int b, bool required = true) {
    const SharedSide s = sharedSide(out_.rooms[a].parts, out_.rooms[b].parts);
    if (!s.exists || s.length() < 2 * margin()) {
      if (!required) return false;
      throw InvalidArgument(where_ + ": rooms " + out_.rooms[a].name + " and " + out_.rooms[b].name +
                            " share no wall wide enough for a door");
    }
    out_.doors.push_back(
        {out_.rooms[a].name, out_.rooms[b].name, rng_.uniform(margin(), s.length() - margin()), c_.door_width});
    return true;
  }

  double sharedLength(int a, int b) const {
    const SharedSide s = sharedSide(out_.rooms[a].parts, out_.rooms[b].parts);
    return s.exists ? s.length() : 0.0;
  }

  // The number of rooms of the spec's widths that fills `length`, nearest `preferred`; 0 when none fits.
  int fitting(double length, int preferred) const {
    const int most = static_cast<int>(std::floor(length / l_.room_width[0] + kEps));
    const int least = std::max(1, static_cast<int>(std::ceil(length / l_.room_width[1] - kEps)));
    if (most < least) return 0;
    return std::clamp(preferred, least, most);
  }

  // Rooms side by side along x over [x0, x1] x [ya, yb], west to east.
  std::vector<int> row(double x0, double x1, double ya, double yb, int preferred) {
    std::vector<int> rooms;
    const int n = fitting(x1 - x0, preferred);
    double x = x0;
    for (double w : partition(x1 - x0, n, l_.room_width[0], l_.room_width[1], rng_, where_)) {
      rooms.push_back(add("r", RoomType::Room, {{x, ya, x + w, yb}}));
      x += w;
    }
    return rooms;
  }

  // Doors between neighbours of a row, each with probability p (1: a chain every room is reached through).
  void chain(const std::vector<int>& rooms, double p) {
    for (std::size_t i = 1; i < rooms.size(); ++i) {
      if (p >= 1 || rng_.uniform() < p) connect(rooms[i - 1], rooms[i], p >= 1);
    }
  }

  // Each room of a row to the one of `hubs` it shares the longest wall with, or, when that wall is too short for a
  // door, to its neighbour in the row.
  void toHubs(const std::vector<int>& rooms, const std::vector<int>& hubs) {
    for (std::size_t i = 0; i < rooms.size(); ++i) {
      int best = -1;
      for (int h : hubs) {
        if (best < 0 || sharedLength(rooms[i], h) > sharedLength(rooms[i], best) + kEps) best = h;
      }
      if (best >= 0 && connect(rooms[i], best, false)) continue;
      if (rooms.size() < 2) throw InvalidArgument(where_ + ": room " + out_.rooms[rooms[i]].name + " has no way in");
      connect(rooms[i], rooms[i > 0 ? i - 1 : 1]);
    }
  }

  // Rooms on both sides of a corridor, in suites of 2-3 of which one opens onto it.
  void suites() {
    const int corridor = add("corridor", RoomType::Corridor, {{0, y0_, l_.length, y1_}});
    for (const auto& rooms : {row(0, l_.length, 0, y0_, l_.rooms[0]), row(0, east_, y1_, y2_, l_.rooms[1])}) {
      for (std::size_t i = 0; i < rooms.size();) {
        const std::size_t size = std::min<std::size_t>(2 + rng_.index(2), rooms.size() - i);
        connect(rooms[i + rng_.index(size)], corridor);
        for (std::size_t j = i + 1; j < i + size; ++j) connect(rooms[j - 1], rooms[j]);
        i += size;
      }
    }
  }

  // Two rows of rooms, each opening into the next, joined at both ends; no corridor.
  void enfilade() {
    std::vector<int> lower = row(0, east_, 0, y1_, l_.rooms[0]);
    if (c_.with_stairs) lower.push_back(add("r", RoomType::Room, {{east_, 0, l_.length, y1_}}));
    const std::vector<int> upper = row(0, east_, y1_, y2_, l_.rooms[1]);
    chain(lower, 1);
    chain(upper, 1);
    if (upper.empty()) return;
    connect(lower.front(), upper.front());
    int below = lower.front();
    for (int r : lower) {
      if (sharedLength(r, upper.back()) > sharedLength(below, upper.back()) + kEps) below = r;
    }
    if (below != lower.front() || upper.size() > 1) connect(below, upper.back(), false);
  }

  // An open hall over the corridor band and the upper row at the west end, a corridor on to the stairwell, rooms
  // below opening onto the hall or the corridor, rooms above the corridor.
  void hall() {
    const double depth = y2_ - y0_;
    double x_hall = std::clamp(rng_.uniform(kHallArea[0], kHallArea[1]) / depth, l_.room_width[0], east_);
    if (east_ - x_hall < l_.room_width[0]) x_hall = east_;  // no room fits beside it above the corridor
    const int hall = add("hall", RoomType::Room, {{0, y0_, x_hall, y2_}});
    std::vector<int> hubs{hall};
    if (x_hall < l_.length - kEps) {
      hubs.push_back(add("corridor", RoomType::Corridor, {{x_hall, y0_, l_.length, y1_}}));
      connect(hall, hubs.back());
      const std::vector<int> upper = row(x_hall, east_, y1_, y2_, l_.rooms[1]);
      toHubs(upper, {hubs.back()});
      chain(upper, l_.inner_door_probability);
    }
    const std::vector<int> lower = row(0, l_.length, 0, y0_, l_.rooms[0]);
    toHubs(lower, hubs);
    chain(lower, l_.inner_door_probability);
  }

  // A corridor along x that turns north through the upper row: a T (it runs the whole length) or an L (it starts
  // at the turn; west of it a block of rooms that open into each other).
  void turning() {
    const double cw = l_.corridor_width;
    double x_turn = std::min(l_.length * rng_.uniform(kTurnPosition[0], kTurnPosition[1]), east_ - cw);
    if (east_ - cw - x_turn < l_.room_width[0]) x_turn = east_ - cw;  // no room would fit east of the turn
    if (x_turn < l_.room_width[0]) throw InvalidArgument(where_ + ": the building is too short for a turning corridor");
    const bool tee = rng_.uniform() < 0.5;
    const int corridor = add("corridor", RoomType::Corridor,
                             {{tee ? 0.0 : x_turn, y0_, l_.length, y1_}, {x_turn, y1_, x_turn + cw, y2_}});
    const std::vector<int> east_rooms = row(x_turn + cw, east_, y1_, y2_, l_.rooms[1] / 2);
    toHubs(east_rooms, {corridor});
    std::vector<int> hubs{corridor};
    if (tee) {
      toHubs(row(0, x_turn, y1_, y2_, l_.rooms[1] - l_.rooms[1] / 2), {corridor});
    } else {
      const std::vector<int> west = row(0, x_turn, y0_, y2_, l_.rooms[1] - l_.rooms[1] / 2);
      chain(west, 1);
      if (!west.empty()) connect(west.back(), corridor);
      hubs.insert(hubs.end(), west.begin(), west.end());
    }
    const std::vector<int> lower = row(0, l_.length, 0, y0_, l_.rooms[0]);
    toHubs(lower, hubs);
    chain(lower, l_.inner_door_probability);
  }

  const LayoutSpec& l_;
  const FloorPlanContext& c_;
  Rng& rng_;
  const std::string prefix_, where_;
  const double y0_, y1_, y2_, east_;  // the rows' edges; east_: where the stairwell begins (or the length)
  FloorLayout out_;
  int number_ = 0;
};

// The side of a room's rectangle on the floor's outer edge (y = 0 or y = top), where a closet goes; 0 when none.
int backSide(const Rect& r, double top) {
  if (std::abs(r.min_y) < kEps) return -1;
  if (std::abs(r.max_y - top) < kEps) return +1;
  return 0;
}

// Whether one of the room's doors is on its side wall at x.
bool doorOnSide(const FloorLayout& f, const RoomSpec& room, double x) {
  for (const DoorSpec& d : f.doors) {
    if (d.room_a != room.name && d.room_b != room.name) continue;
    const std::string& other = d.room_a == room.name ? d.room_b : d.room_a;
    for (const RoomSpec& r : f.rooms) {
      if (r.name != other) continue;
      const SharedSide s = sharedSide(room.parts, r.parts);
      if (s.exists && !s.along_x && std::abs(s.coordinate - x) < kEps) return true;
    }
  }
  return false;
}

// Carves a closet out of the room at its back wall: in a corner whose side wall has no door (an L), or in the
// middle (a U); the closet opens into the room.
void carveCloset(FloorLayout& f, std::size_t index, double top, const FloorPlanContext& c, Rng& rng, int* number) {
  const Rect r = f.rooms[index].parts.front();
  const int back = backSide(r, top);
  const double w = rng.uniform(kClosetWidth[0], kClosetWidth[1]), d = rng.uniform(kClosetDepth[0], kClosetDepth[1]);
  std::vector<double> starts;  // the closet's west edge
  if (!doorOnSide(f, f.rooms[index], r.min_x)) starts.push_back(r.min_x);
  if (!doorOnSide(f, f.rooms[index], r.max_x)) starts.push_back(r.max_x - w);
  if (r.width() >= w + 2 * kUShapeSideWidth)
    starts.push_back(rng.uniform(r.min_x + kUShapeSideWidth, r.max_x - kUShapeSideWidth - w));
  if (starts.empty()) return;
  const double x = starts[rng.index(starts.size())];
  const double y_in = back < 0 ? r.min_y + d : r.max_y - d;  // the closet's inner side
  const Rect closet = back < 0 ? Rect{x, r.min_y, x + w, y_in} : Rect{x, y_in, x + w, r.max_y};
  std::vector<Rect> parts;
  if (x > r.min_x + kEps) parts.push_back({r.min_x, r.min_y, x, r.max_y});
  parts.push_back(back < 0 ? Rect{x, y_in, x + w, r.max_y} : Rect{x, r.min_y, x + w, y_in});
  if (x + w < r.max_x - kEps) parts.push_back({x + w, r.min_y, r.max_x, r.max_y});
  f.rooms[index].parts = parts;
  const std::string name = "f" + std::to_string(c.floor) + ".closet" + std::to_string(++*number);
  f.rooms.push_back({name, RoomType::Room, {closet}});
  const SharedSide s = sharedSide(f.rooms.back().parts, f.rooms[index].parts);
  const double m = c.door_width / 2 + c.wall + kDoorClearance;
  f.doors.push_back({name, f.rooms[index].name, s.length() >= 2 * m ? rng.uniform(m, s.length() - m) : -1,
                     std::min(c.door_width, s.length() - 2 * c.wall - 0.1)});
}

void carveClosets(FloorLayout& f, const LayoutSpec& l, const FloorPlanContext& c, Rng& rng) {
  const double top = l.depth[0] + l.corridor_width + l.depth[1];
  int number = 0;
  const std::size_t rooms = f.rooms.size();
  for (std::size_t i = 0; i < rooms; ++i) {
    const RoomSpec& room = f.rooms[i];
    if (room.type != RoomType::Room || room.parts.size() != 1) continue;
    const Rect& r = room.parts.front();
    if (r.width() < kClosetRoomMinWidth || r.depth() < kClosetRoomMinDepth || backSide(r, top) == 0) continue;
    if (rng.uniform() < l.closet_probability) carveCloset(f, i, top, c, rng, &number);
  }
}

}  // namespace

FloorLayout generateFloor(const LayoutSpec& spec, const FloorPlanContext& context, Rng& rng) {
  LayoutStyle style = spec.style;
  if (style == LayoutStyle::Mixed) {
    static constexpr LayoutStyle kStyles[] = {LayoutStyle::Corridor, LayoutStyle::Suites, LayoutStyle::Enfilade,
                                              LayoutStyle::Hall, LayoutStyle::Turning};
    style = kStyles[rng.index(std::size(kStyles))];
  }
  FloorLayout out =
      style == LayoutStyle::Corridor ? corridorFloor(spec, context, rng) : FloorPlanner(spec, context, rng).plan(style);
  if (spec.closet_probability > 0) carveClosets(out, spec, context, rng);
  if (context.with_stairs) {
    const double y1 = spec.depth[0] + spec.corridor_width;
    out.rooms.push_back({"f" + std::to_string(context.floor) + ".stairs",
                         RoomType::Stairs,
                         {{spec.length - context.stair_length, y1, spec.length, y1 + spec.depth[1]}}});
  }
  return out;
}

}  // namespace strata::sim
