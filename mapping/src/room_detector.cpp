#include "strata/mapping/room_detector.h"

#include "extent.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "strata/core/angles.h"

namespace strata {
namespace {

// Two walls of a pair face each other over at least this much of their length.
constexpr double kMinFacingOverlap = 1.0;  // [m]
// Consecutive path points farther apart than this are a jump (a gap in the keyframes), not a walk between them.
constexpr double kMaxPathStep = 2.0;  // [m]
// A wall stands between two others, or inside a stretch, when it is at least this far in from the ends.
constexpr double kInsideMargin = 0.3;  // [m]
// A wall crossing a corridor closes it when it spans this share of the corridor's width, where the robot did not
// walk through it (this far in from the corridor's walls).
constexpr double kCrossingShare = 0.7;
constexpr double kWalkedThroughMargin = 0.2;  // [m]
// A wall parallel to a corridor's pair, between them, splits it when the two run side by side over this.
constexpr double kSplitOverlap = 1.0;  // [m]
// A room's wall spans its side when it covers half of it (to within the overlap margin); a parallel wall inside
// the room cuts it when it reaches this far along its side.
constexpr double kSpanShare = 0.5;
constexpr double kCutOverlap = 0.5;  // [m]

struct Wall {
  int index;
  Vector2 normal;  // horizontal, unit, into the free space
  double offset;   // n . x + offset = 0
  Vector3 lo, hi;  // extent
};

// The interval of a wall's patch along direction u.
std::pair<double, double> spanAlong(const Wall& w, const Vector2& u) { return detail::spanAlong(w.lo, w.hi, u); }

// Two walls facing each other: antiparallel normals, each in front of the other; the gap between them.
bool facing(const Wall& a, const Wall& b, double cos_parallel, double* gap) {
  if (a.normal.dot(b.normal) > -cos_parallel) return false;
  // Along a's normal, a sits at s_a = -offset_a and b at s_b = offset_b (b's normal is -a's).
  const double s_a = -a.offset, s_b = b.offset;
  *gap = s_b - s_a;
  return *gap > 0;
}

// Whether a path of the floor crosses wall k's line between positions lo and hi along direction `across` (both
// measured as across . p): the robot walked through there, so the wall does not close that stretch.
bool walkedThrough(const Wall& k, const Vector2& across, double lo, double hi, const std::vector<RobotPath>& paths,
                   int floor) {
  for (const RobotPath& path : paths) {
    if (path.floor != floor) continue;
    for (std::size_t i = 1; i < path.points.size(); ++i) {
      const Vector2 &p = path.points[i - 1], &q = path.points[i];
      const double sp = k.normal.dot(p) + k.offset, sq = k.normal.dot(q) + k.offset;
      if ((sp > 0) == (sq > 0) || (q - p).norm() > kMaxPathStep) continue;
      const Vector2 x = p + (sp / (sp - sq)) * (q - p);
      if (across.dot(x) > lo && across.dot(x) < hi) return true;
    }
  }
  return false;
}

// Two walls facing each other across free space; a and b index the floor's walls.
struct Pair {
  int a, b;
  double gap;
};

// One floor's walls, and what the detector compares them with.
struct FloorWalls {
  int floor = -1;
  std::vector<Wall> walls;
  const RoomDetectorOptions& o;
  const std::vector<RobotPath>& paths;
  double cos_parallel, sin_perpendicular;
};

std::vector<Wall> wallsOf(const std::vector<MapPlane>& planes, int floor) {
  std::vector<Wall> walls;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    const MapPlane& p = planes[i];
    if (p.kind != PlaneKind::Wall || p.floor != floor) continue;
    const Vector2 n = p.plane.normal().head<2>().normalized();
    walls.push_back(
        {static_cast<int>(i), n, p.plane.distance() / p.plane.normal().head<2>().norm(), p.extent_min, p.extent_max});
  }
  return walls;
}

// Opposite pairs: walls facing each other across free space, over some length at least.
std::vector<Pair> facingPairs(const FloorWalls& f) {
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < f.walls.size(); ++i) {
    for (std::size_t j = i + 1; j < f.walls.size(); ++j) {
      double gap;
      if (!facing(f.walls[i], f.walls[j], f.cos_parallel, &gap) || gap < f.o.min_width || gap > f.o.max_width) continue;
      const Vector2 u(-f.walls[i].normal.y(), f.walls[i].normal.x());
      const auto [ai, bi] = spanAlong(f.walls[i], u);
      const auto [aj, bj] = spanAlong(f.walls[j], u);
      if (std::min(bi, bj) - std::max(ai, aj) < kMinFacingOverlap) continue;
      pairs.push_back({static_cast<int>(i), static_cast<int>(j), gap});
    }
  }
  return pairs;
}

// Whether another wall closes the corridor candidate on `pair` (common stretch s0..s1 along u): a perpendicular
// wall across it where the robot did not walk through (a row of rooms between an outer wall and a corridor wall
// looks the same, but partitions cross it), or a parallel wall between the pair along the stretch (the pair would
// then be the far sides of a corridor and the rooms beside it).
bool corridorClosed(const FloorWalls& f, const Pair& pair, const Vector2& u, double s0, double s1) {
  const Wall &a = f.walls[pair.a], &b = f.walls[pair.b];
  const double across0 = -a.offset, across1 = -a.offset + pair.gap;  // positions along a's normal
  for (const Wall& k : f.walls) {
    const double along = k.normal.dot(u);
    if (std::abs(along) < f.cos_parallel) continue;  // not perpendicular to the pair
    const double position = -k.offset / along;
    if (position < s0 + kInsideMargin || position > s1 - kInsideMargin) continue;
    const auto [k0, k1] = spanAlong(k, a.normal);
    if (std::min(k1, across1) - std::max(k0, across0) > kCrossingShare * pair.gap &&
        !walkedThrough(k, a.normal, across0 + kWalkedThroughMargin, across1 - kWalkedThroughMargin, f.paths, f.floor)) {
      return true;
    }
  }
  for (const Wall& k : f.walls) {
    if (&k == &a || &k == &b || std::abs(k.normal.dot(a.normal)) < f.cos_parallel) continue;
    const double position = -k.offset * k.normal.dot(a.normal);  // along a's normal
    if (position < across0 + kInsideMargin || position > across1 - kInsideMargin) continue;
    const auto [k0, k1] = spanAlong(k, u);
    if (std::min(k1, s1) - std::max(k0, s0) > kSplitOverlap) return true;
  }
  return false;
}

// Corridors (S-Graphs' two-wall rooms): a pair facing each other over at least corridor_ratio times its gap is a
// corridor spanning their common stretch.
std::optional<DetectedRoom> corridorOn(const FloorWalls& f, const Pair& pair) {
  const Wall &a = f.walls[pair.a], &b = f.walls[pair.b];
  const Vector2 u(-a.normal.y(), a.normal.x());
  const auto [a0, a1] = spanAlong(a, u);
  const auto [b0, b1] = spanAlong(b, u);
  const double s0 = std::max(a0, b0), s1 = std::min(a1, b1);
  if (s1 - s0 < f.o.corridor_ratio * pair.gap || corridorClosed(f, pair, u, s0, s1)) return std::nullopt;
  DetectedRoom r;
  r.floor = f.floor;
  r.corridor = true;
  r.walls = {a.index, b.index};
  const Vector2 base = -a.offset * a.normal;  // a point on a's line
  const Vector2 across = pair.gap * a.normal;
  const Vector2 p0 = base + (s0 - u.dot(base)) * u, p1 = base + (s1 - u.dot(base)) * u;
  r.footprint = detail::counterClockwise({p0, p1, p1 + across, p0 + across});
  for (const Vector2& v : r.footprint) r.center += v / 4;
  r.width = pair.gap;
  r.depth = s1 - s0;
  return r;
}

// Wall w spans its side p0..p1 of a rectangle (to within the margin).
bool spansSide(const FloorWalls& f, const Wall& w, const Vector2& p0, const Vector2& p1) {
  const Vector2 u(-w.normal.y(), w.normal.x());
  const auto [lo, hi] = spanAlong(w, u);
  const double s0 = std::min(u.dot(p0), u.dot(p1)), s1 = std::max(u.dot(p0), u.dot(p1));
  return std::min(hi, s1) - std::max(lo, s0) > kSpanShare * (s1 - s0) - f.o.overlap_margin;
}

// Wall k, parallel to the pair w1, w2 (gap apart) and strictly between them, reaches into the room along its side
// p0..p1.
bool cutsRoom(const FloorWalls& f, const Wall& k, const Wall& w1, const Wall& w2, double gap, const Vector2& p0,
              const Vector2& p1) {
  double g;
  if (k.normal.dot(w1.normal) > f.cos_parallel) {
    if (!facing(k, w2, f.cos_parallel, &g)) return false;
  } else if (k.normal.dot(w2.normal) > f.cos_parallel) {
    if (!facing(k, w1, f.cos_parallel, &g)) return false;
  } else {
    return false;
  }
  if (g < kInsideMargin || g > gap - kInsideMargin) return false;
  const Vector2 u(-k.normal.y(), k.normal.x());
  const auto [lo, hi] = spanAlong(k, u);
  const double s0 = std::min(u.dot(p0), u.dot(p1)), s1 = std::max(u.dot(p0), u.dot(p1));
  return std::min(hi, s1) - std::max(lo, s0) > kCutOverlap;
}

// Rooms: two perpendicular pairs, each wall spanning its side, no other wall cutting through.
std::optional<DetectedRoom> roomOn(const FloorWalls& f, const Pair& p, const Pair& q) {
  const Wall &a = f.walls[p.a], &b = f.walls[p.b], &c = f.walls[q.a], &d = f.walls[q.b];
  if (std::abs(a.normal.dot(c.normal)) > f.sin_perpendicular) return std::nullopt;  // the pairs must be perpendicular
  // Corners: intersections of the boundary lines n . x + offset = 0.
  const auto corner = [](const Wall& w1, const Wall& w2) {
    Matrix2 A;
    A << w1.normal.transpose(), w2.normal.transpose();
    return Vector2(A.inverse() * Vector2(-w1.offset, -w2.offset));
  };
  const std::vector<Vector2> footprint{corner(a, c), corner(b, c), corner(b, d), corner(a, d)};
  if (!spansSide(f, a, footprint[0], footprint[3]) || !spansSide(f, b, footprint[1], footprint[2]) ||
      !spansSide(f, c, footprint[0], footprint[1]) || !spansSide(f, d, footprint[2], footprint[3])) {
    return std::nullopt;
  }
  for (const Wall& k : f.walls) {
    if (k.index == a.index || k.index == b.index || k.index == c.index || k.index == d.index) continue;
    if (cutsRoom(f, k, a, b, p.gap, footprint[0], footprint[3]) ||
        cutsRoom(f, k, c, d, q.gap, footprint[0], footprint[1])) {
      return std::nullopt;
    }
  }
  DetectedRoom r;
  r.floor = f.floor;
  r.walls = {a.index, b.index, c.index, d.index};
  r.footprint = detail::counterClockwise(footprint);
  for (const Vector2& v : footprint) r.center += v / 4;
  r.width = p.gap;
  r.depth = q.gap;
  return r;
}

// One floor's corridors, then its rooms; rooms built on a corridor's pair are parts of it and not kept.
void detectOnFloor(const FloorWalls& f, std::vector<DetectedRoom>* rooms) {
  const std::vector<Pair> pairs = facingPairs(f);
  std::vector<bool> corridor(pairs.size(), false);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    if (std::optional<DetectedRoom> r = corridorOn(f, pairs[p])) {
      corridor[p] = true;
      rooms->push_back(std::move(*r));
    }
  }
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    if (corridor[p]) continue;
    for (std::size_t q = p + 1; q < pairs.size(); ++q) {
      if (corridor[q]) continue;
      if (std::optional<DetectedRoom> r = roomOn(f, pairs[p], pairs[q])) rooms->push_back(std::move(*r));
    }
  }
}

}  // namespace

std::vector<DetectedRoom> detectRooms(const std::vector<MapPlane>& planes, const RoomDetectorOptions& o,
                                      const std::vector<RobotPath>& paths) {
  std::vector<DetectedRoom> rooms;
  int max_floor = -1;
  for (const MapPlane& p : planes) max_floor = std::max(max_floor, p.floor);
  for (int floor = -1; floor <= max_floor; ++floor) {
    const FloorWalls f{
        floor, wallsOf(planes, floor), o, paths, std::cos(deg2rad(o.parallel_deg)), std::sin(deg2rad(o.parallel_deg))};
    detectOnFloor(f, &rooms);
  }
  return rooms;
}

}  // namespace strata
