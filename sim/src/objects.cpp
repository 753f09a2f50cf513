// Furniture by room use, placed clear of the route and the doors.
#include <algorithm>
#include <cmath>

#include "strata/sim/trajectory.h"

namespace strata::sim {
namespace {

// Class-typical sizes [m]: footprint along the object's own x and y, and height.
Vector3 nominalSize(int label) {
  static const Vector3 sizes[] = {{0.5, 0.5, 0.9},  {1.4, 0.8, 0.75}, {1.9, 0.9, 0.85}, {2.0, 1.5, 0.55},
                                  {0.55, 0.2, 0.4}, {0.4, 0.4, 1.1},  {0.9, 0.45, 1.8}};
  return sizes[label];
}

enum Class { kChair, kTable, kSofa, kBed, kMonitor, kPlant, kCabinet };

constexpr double kClosetArea = 4.0;          // [m^2] a room smaller is a closet
constexpr double kHallArea = 60.0;           // [m^2] a room larger is an open hall
constexpr double kHallAreaPerIsland = 30.0;  // [m^2] of hall per furniture island (at density 1)

double segmentToRect(const Vector2& a, const Vector2& b, const Rect& r) {
  // Sampling the segment is exact enough at the clearances used here (0.1 m steps).
  const int n = std::max(1, static_cast<int>((b - a).norm() / 0.1));
  double best = 1e300;
  for (int i = 0; i <= n; ++i) {
    const Vector2 p = a + (b - a) * (static_cast<double>(i) / n);
    const double dx = std::max({r.min_x - p.x(), 0.0, p.x() - r.max_x});
    const double dy = std::max({r.min_y - p.y(), 0.0, p.y() - r.max_y});
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

class Furnisher {
 public:
  Furnisher(World& w, const std::vector<Waypoint>& route, Rng& rng) : w_(w), rng_(rng) {
    for (std::size_t i = 1; i < route.size(); ++i) {
      if (route[i].floor == route[i - 1].floor) {
        segments_.push_back({route[i].floor, route[i - 1].position.head<2>(), route[i].position.head<2>()});
      }
    }
  }

  // Furnishes a room by a use drawn for it (by its size for halls and closets), and records the use.
  void furnish(Room& room, double density) {
    const int extra = static_cast<int>(std::lround(density * 2));
    if (room.type == RoomType::Corridor) {
      for (int i = 0; i < extra; ++i) place(room, i % 2 ? kCabinet : kPlant, true);
      return;
    }
    if (room.type != RoomType::Room) return;
    const double floor_area = area(room.parts);
    if (floor_area < kClosetArea) {
      room.use = RoomUse::Storage;
      if (density > 0) furnishCloset(room, extra);
      return;
    }
    if (floor_area > kHallArea) {
      room.use = RoomUse::Lounge;
      if (density > 0) furnishHall(room, density, extra);
      return;
    }
    if (density <= 0) return;
    // The use drawn first, then the others in a drawn order, until one whose defining furniture fits (clear of
    // the route and the doors): a room's furniture says what it is, as it would in a real building.
    static constexpr RoomUse kUses[] = {RoomUse::Office, RoomUse::Meeting, RoomUse::Lounge, RoomUse::Bedroom};
    std::vector<std::size_t> order{rng_.index(4)};
    for (int attempt = 0; attempt < kAttemptsPerUse * 4; ++attempt) {
      if (attempt > 0 && attempt % kAttemptsPerUse == 0) order.push_back(nextUse(order));
      const std::size_t use = order.back();
      if (furnishAs(room, use, extra)) {
        room.use = kUses[use];
        return;
      }
    }
  }

 private:
  static constexpr int kAttemptsPerUse = 4;

  // A use not tried yet, drawn.
  std::size_t nextUse(const std::vector<std::size_t>& tried) {
    std::vector<std::size_t> left;
    for (std::size_t u = 0; u < 4; ++u) {
      if (std::find(tried.begin(), tried.end(), u) == tried.end()) left.push_back(u);
    }
    return left.empty() ? tried.back() : left[rng_.index(left.size())];
  }

  // Furnishes the room for one use; when its defining furniture (an office's desk, a meeting room's table with two
  // chairs or more, a lounge's sofa, a bedroom's bed) does not fit, takes back what it placed and says so.
  bool furnishAs(Room& room, std::size_t use, int extra) {
    const std::size_t objects = w_.objects.size(), solids = w_.solids.size();
    bool defined = false;
    switch (use) {
      case 0: {  // office
        const int desk = place(room, kTable, true);
        defined = desk >= 0;
        if (desk >= 0) {
          onTop(desk, kMonitor);
          around(desk, 1 + static_cast<int>(rng_.index(2)));
        }
        place(room, kCabinet, true);
        for (int i = 0; i < extra - 1; ++i) place(room, kPlant, true);
        break;
      }
      case 1: {  // meeting room
        const int table = place(room, kTable, false);
        if (table >= 0) defined = around(table, 4 + static_cast<int>(rng_.index(3))) >= 2;
        for (int i = 0; i < extra - 1; ++i) place(room, kPlant, true);
        break;
      }
      case 2: {  // lounge
        defined = place(room, kSofa, true) >= 0;
        place(room, kTable, false);
        for (int i = 0; i < extra; ++i) place(room, i % 2 ? kCabinet : kPlant, true);
        break;
      }
      default: {  // bedroom
        defined = place(room, kBed, true) >= 0;
        place(room, kCabinet, true);
        place(room, kChair, true);
        break;
      }
    }
    if (!defined) {
      w_.objects.resize(objects);
      w_.solids.resize(solids);
    }
    return defined;
  }

  struct Segment {
    int floor;
    Vector2 a, b;
  };

  // A closet: a cabinet or two against its walls.
  void furnishCloset(const Room& room, int extra) {
    place(room, kCabinet, true);
    if (extra > 1) place(room, rng_.uniform() < 0.5 ? kCabinet : kPlant, true);
  }

  // An open hall: sofas and plants along its walls, islands in it (a table with chairs, or a sofa facing a table),
  // one per kHallAreaPerIsland.
  void furnishHall(const Room& room, double density, int extra) {
    for (int i = 0; i < extra; ++i) place(room, i % 2 ? kPlant : kSofa, true);
    const int islands = std::max(1, static_cast<int>(std::lround(density * area(room.parts) / kHallAreaPerIsland)));
    for (int i = 0; i < islands; ++i) {
      const int table = place(room, kTable, false);
      if (table < 0) continue;
      if (rng_.uniform() < 0.5) around(table, 3 + static_cast<int>(rng_.index(4)));
      else beside(table, kSofa);
    }
  }

  // An object of this class beside a table's long side.
  void beside(int table_id, int label) {
    const Object table = w_.objects[table_id];
    const Box& b = table.box;
    Vector3 s = nominalSize(label);
    const bool long_x = b.size().x() >= b.size().y();
    if (!long_x) std::swap(s.x(), s.y());
    const double gap = 0.4, side = rng_.uniform() < 0.5 ? -1 : 1;
    const Vector2 c = b.center().head<2>() + side * (long_x ? Vector2(0, 0.5 * (b.size().y() + s.y()) + gap)
                                                            : Vector2(0.5 * (b.size().x() + s.x()) + gap, 0));
    const Rect r{c.x() - s.x() / 2, c.y() - s.y() / 2, c.x() + s.x() / 2, c.y() + s.y() / 2};
    tryAdd(w_.rooms[table.room], label, r, s.z(), long_x ? 0 : 1);
  }

  // Places an object of this class in a free spot of the room (against a wall when `wall`); its id, or -1.
  int place(const Room& room, int label, bool wall) {
    for (int attempt = 0; attempt < 80; ++attempt) {
      Vector3 size = nominalSize(label) * rng_.uniform(0.9, 1.1);
      const int quarter = static_cast<int>(rng_.index(4));
      if (quarter % 2) std::swap(size.x(), size.y());
      const double t = w_.wall_thickness / 2 + 0.05;
      const Rect& part = room.parts.size() == 1 ? room.parts.front() : room.parts[rng_.index(room.parts.size())];
      const Rect free{part.min_x + t, part.min_y + t, part.max_x - t, part.max_y - t};
      if (free.width() < size.x() || free.depth() < size.y()) return -1;
      double x = rng_.uniform(free.min_x, free.max_x - size.x()), y = rng_.uniform(free.min_y, free.max_y - size.y());
      if (wall) {
        switch (rng_.index(4)) {
          case 0: x = free.min_x; break;
          case 1: x = free.max_x - size.x(); break;
          case 2: y = free.min_y; break;
          default: y = free.max_y - size.y(); break;
        }
      }
      const int id = tryAdd(room, label, Rect{x, y, x + size.x(), y + size.y()}, size.z(), quarter);
      if (id >= 0) return id;
    }
    return -1;
  }

  // Up to `chairs` chairs around a table; how many fitted.
  int around(int table_id, int chairs) {
    const Object table = w_.objects[table_id];  // a copy: adding chairs grows the vector
    const Room& room = w_.rooms[table.room];
    const Box& b = table.box;
    const Vector3 s = nominalSize(kChair);
    const double gap = 0.1;
    // Candidate seats: two along each long side, one at each end.
    const bool long_x = b.size().x() >= b.size().y();
    std::vector<Vector2> seats;
    for (double f : {0.3, 0.7}) {
      if (long_x) {
        const double x = b.min.x() + f * b.size().x();
        seats.push_back({x, b.min.y() - gap - s.y() / 2});
        seats.push_back({x, b.max.y() + gap + s.y() / 2});
      } else {
        const double y = b.min.y() + f * b.size().y();
        seats.push_back({b.min.x() - gap - s.x() / 2, y});
        seats.push_back({b.max.x() + gap + s.x() / 2, y});
      }
    }
    const Vector2 c = b.center().head<2>();
    const Vector2 half = (long_x ? Vector2(b.size().x() / 2, 0) : Vector2(0, b.size().y() / 2));
    seats.push_back(c - half - (long_x ? Vector2(gap + s.x() / 2, 0) : Vector2(0, gap + s.y() / 2)));
    seats.push_back(c + half + (long_x ? Vector2(gap + s.x() / 2, 0) : Vector2(0, gap + s.y() / 2)));
    int placed = 0;
    for (std::size_t i = 0; i < seats.size() && chairs > 0; ++i) {
      const Vector2& p = seats[i];
      const Rect r{p.x() - s.x() / 2, p.y() - s.y() / 2, p.x() + s.x() / 2, p.y() + s.y() / 2};
      if (tryAdd(room, kChair, r, s.z(), static_cast<int>(i % 4)) >= 0) --chairs, ++placed;
    }
    return placed;
  }

  void onTop(int table_id, int label) {
    const Object table = w_.objects[table_id];
    const Vector3 size = nominalSize(label);
    const Vector3 c = table.box.center();
    Object o;
    o.id = static_cast<int>(w_.objects.size());
    o.label = label;
    o.room = table.room;
    o.floor = table.floor;
    o.frame = table.frame;
    o.box = Box{{c.x() - size.x() / 2, c.y() - size.y() / 2, table.box.max.z()},
                {c.x() + size.x() / 2, c.y() + size.y() / 2, table.box.max.z() + size.z()}};
    o.yaw = table.yaw;
    commit(o);
  }

  int tryAdd(const Room& room, int label, const Rect& r, double height, int quarter) {
    const double t = w_.wall_thickness / 2;
    const bool inside = std::any_of(room.parts.begin(), room.parts.end(), [&](const Rect& p) {
      return r.min_x >= p.min_x + t && r.max_x <= p.max_x - t && r.min_y >= p.min_y + t && r.max_y <= p.max_y - t;
    });
    if (!inside) return -1;
    const Frame& frame = w_.frames[room.frame];  // r is in it
    for (const Object& o : w_.objects) {
      if (o.floor != room.floor || o.frame != room.frame) continue;
      const Rect q{o.box.min.x(), o.box.min.y(), o.box.max.x(), o.box.max.y()};
      if (std::min(r.max_x, q.max_x) - std::max(r.min_x, q.min_x) > -0.1 &&
          std::min(r.max_y, q.max_y) - std::max(r.min_y, q.min_y) > -0.1) {
        return -1;
      }
    }
    for (const Segment& s : segments_) {
      if (s.floor == room.floor && segmentToRect(frame.fromBuilding(s.a), frame.fromBuilding(s.b), r) < 0.5) return -1;
    }
    for (const Door& d : w_.doors) {
      const Vector2 c = frame.fromBuilding(w_.frames[d.frame].toBuilding(d.center));
      if (d.floor == room.floor && segmentToRect(c, c, r) < 1.0) return -1;
    }
    Object o;
    o.id = static_cast<int>(w_.objects.size());
    o.label = label;
    o.room = room.id;
    o.floor = room.floor;
    o.frame = room.frame;
    const double z = w_.floors[room.floor].elevation;
    o.box = Box{{r.min_x, r.min_y, z}, {r.max_x, r.max_y, z + height}};
    o.yaw = quarter * M_PI / 2;
    return commit(o);
  }

  int commit(const Object& o) {
    w_.objects.push_back(o);
    Solid s;
    s.kind = SurfaceKind::Object;
    s.floor = o.floor;
    s.owner = o.id;
    s.box = o.box;
    s.frame = o.frame;
    w_.solids.push_back(s);
    return o.id;
  }

  World& w_;
  Rng& rng_;
  std::vector<Segment> segments_;
};

}  // namespace

void placeObjects(World& world, const std::vector<Waypoint>& route, const ObjectSpec& spec, Rng& rng) {
  Furnisher furnisher(world, route, rng);
  for (Room& room : world.rooms) furnisher.furnish(room, spec.density);
}

}  // namespace strata::sim
