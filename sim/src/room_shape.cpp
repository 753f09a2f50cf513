#include "strata/sim/room_shape.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <tuple>

#include "strata/core/errors.h"

namespace strata::sim {
namespace {

constexpr double kEps = 1e-6;
using Interval = std::pair<double, double>;

long quantized(double v) { return std::lround(v / kEps); }

// The four sides of a rectangle as boundary edges.
std::vector<BoundaryEdge> sidesOf(const Rect& r) {
  return {{false, r.min_x, r.min_y, r.max_y, +1},
          {false, r.max_x, r.min_y, r.max_y, -1},
          {true, r.min_y, r.min_x, r.max_x, +1},
          {true, r.max_y, r.min_x, r.max_x, -1}};
}

// [begin, end] minus the (unsorted) intervals cut.
std::vector<Interval> subtract(Interval span, std::vector<Interval> cut) {
  std::sort(cut.begin(), cut.end());
  std::vector<Interval> out;
  double start = span.first;
  for (const auto& [a, b] : cut) {
    if (b <= start + kEps) continue;
    if (a >= span.second - kEps) break;
    if (a > start + kEps) out.push_back({start, a});
    start = std::max(start, b);
  }
  if (span.second > start + kEps) out.push_back({start, span.second});
  return out;
}

bool interiorsOverlap(const Rect& a, const Rect& b) {
  return std::min(a.max_x, b.max_x) - std::max(a.min_x, b.min_x) > kEps &&
         std::min(a.max_y, b.max_y) - std::max(a.min_y, b.min_y) > kEps;
}

std::string describe(const Rect& r) {
  std::ostringstream os;
  os << "[" << r.min_x << ", " << r.min_y << "] - [" << r.max_x << ", " << r.max_y << "]";
  return os.str();
}

// Parts must not overlap and must join, side to side, into one region.
void checkParts(const std::vector<Rect>& parts, const std::string& where) {
  if (parts.empty()) throw InvalidArgument(where + ": a room needs at least one rectangle");
  for (const Rect& r : parts) {
    if (!(r.width() > kEps && r.depth() > kEps) || !std::isfinite(r.width() + r.depth() + r.min_x + r.min_y)) {
      throw InvalidArgument(where + ": the part " + describe(r) + " has no area");
    }
  }
  std::vector<bool> reached(parts.size(), false);
  std::vector<std::size_t> stack{0};
  reached[0] = true;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < parts.size(); ++j) {
      if (j == i) continue;
      if (interiorsOverlap(parts[i], parts[j])) {
        throw InvalidArgument(where + ": its parts " + describe(parts[i]) + " and " + describe(parts[j]) + " overlap");
      }
      if (!reached[j] && sharedSide(parts[i], parts[j]).exists) {
        reached[j] = true;
        stack.push_back(j);
      }
    }
  }
  if (std::find(reached.begin(), reached.end(), false) != reached.end()) {
    throw InvalidArgument(where + ": its parts do not join into one region");
  }
}

Vector2 startOf(const BoundaryEdge& e) {
  if (e.along_x) return e.inward > 0 ? Vector2(e.begin, e.coordinate) : Vector2(e.end, e.coordinate);
  return e.inward > 0 ? Vector2(e.coordinate, e.end) : Vector2(e.coordinate, e.begin);
}

Vector2 endOf(const BoundaryEdge& e) {
  if (e.along_x) return e.inward > 0 ? Vector2(e.end, e.coordinate) : Vector2(e.begin, e.coordinate);
  return e.inward > 0 ? Vector2(e.coordinate, e.begin) : Vector2(e.coordinate, e.end);
}

std::pair<long, long> vertexKey(const Vector2& p) { return {quantized(p.x()), quantized(p.y())}; }

double shoelace(const std::vector<Vector2>& polygon) {
  double a = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2& p = polygon[i];
    const Vector2& q = polygon[(i + 1) % polygon.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

}  // namespace

std::vector<BoundaryEdge> boundaryEdges(const std::vector<Rect>& parts) {
  // Line (along_x, inward, coordinate) -> its exact coordinate and the pieces on it.
  std::map<std::tuple<bool, int, long>, std::pair<double, std::vector<Interval>>> lines;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    for (const BoundaryEdge& side : sidesOf(parts[i])) {
      std::vector<Interval> inner;  // where another part lies across this side
      for (std::size_t j = 0; j < parts.size(); ++j) {
        if (j == i) continue;
        for (const BoundaryEdge& other : sidesOf(parts[j])) {
          if (other.along_x == side.along_x && other.inward == -side.inward &&
              std::abs(other.coordinate - side.coordinate) < kEps) {
            inner.push_back({other.begin, other.end});
          }
        }
      }
      auto& line = lines[{side.along_x, side.inward, quantized(side.coordinate)}];
      if (line.second.empty()) line.first = side.coordinate;
      for (const Interval& piece : subtract({side.begin, side.end}, inner)) line.second.push_back(piece);
    }
  }
  std::vector<BoundaryEdge> edges;
  for (auto& [key, line] : lines) {
    auto& pieces = line.second;
    std::sort(pieces.begin(), pieces.end());
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (k > 0 && pieces[k].first <= edges.back().end + kEps) {
        edges.back().end = std::max(edges.back().end, pieces[k].second);
        continue;
      }
      edges.push_back({std::get<0>(key), line.first, pieces[k].first, pieces[k].second, std::get<1>(key)});
    }
  }
  std::stable_sort(edges.begin(), edges.end(), [](const BoundaryEdge& a, const BoundaryEdge& b) {
    return std::make_tuple(a.along_x, a.inward < 0, a.coordinate, a.begin) <
           std::make_tuple(b.along_x, b.inward < 0, b.coordinate, b.begin);
  });
  return edges;
}

std::vector<Vector2> outline(const std::vector<Rect>& parts, const std::string& where) {
  checkParts(parts, where);
  const std::vector<BoundaryEdge> edges = boundaryEdges(parts);
  std::map<std::pair<long, long>, std::size_t> leaving;  // vertex -> the edge that starts there
  std::size_t first = edges.size();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!leaving.emplace(vertexKey(startOf(edges[i])), i).second) {
      throw InvalidArgument(where + ": its parts touch only at a corner");
    }
    const BoundaryEdge& e = edges[i];
    if (e.along_x && e.inward > 0 &&
        (first == edges.size() ||
         std::make_pair(e.coordinate, e.begin) < std::make_pair(edges[first].coordinate, edges[first].begin))) {
      first = i;
    }
  }
  std::vector<Vector2> polygon;
  std::size_t at = first;
  do {
    polygon.push_back(startOf(edges[at]));
    const auto next = leaving.find(vertexKey(endOf(edges[at])));
    if (next == leaving.end() || polygon.size() > edges.size()) {
      throw InvalidArgument(where + ": its boundary does not close");
    }
    at = next->second;
  } while (at != first);
  if (polygon.size() != edges.size()) throw InvalidArgument(where + ": its parts enclose a hole");
  return polygon;
}

std::vector<Rect> rectanglesOf(const std::vector<Vector2>& polygon, const std::string& where) {
  if (polygon.size() < 4) throw InvalidArgument(where + ": a polygon needs at least 4 corners");
  std::vector<double> xs;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2& p = polygon[i];
    const Vector2& q = polygon[(i + 1) % polygon.size()];
    if (!p.allFinite()) throw InvalidArgument(where + ": corner " + std::to_string(i) + " is not finite");
    const bool along_x = std::abs(p.y() - q.y()) < kEps, along_y = std::abs(p.x() - q.x()) < kEps;
    if (along_x == along_y) {
      throw InvalidArgument(where + ": edge " + std::to_string(i) + " " +
                            (along_x ? "has no length" : "is neither along x nor along y"));
    }
    xs.push_back(p.x());
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end(), [](double a, double b) { return b - a < kEps; }), xs.end());
  std::vector<Rect> rects;
  std::vector<std::size_t> open;  // rects of the previous strip
  for (std::size_t s = 0; s + 1 < xs.size(); ++s) {
    const double mid = 0.5 * (xs[s] + xs[s + 1]);
    std::vector<double> ys;  // where the strip's centre line crosses the boundary
    for (std::size_t i = 0; i < polygon.size(); ++i) {
      const Vector2& p = polygon[i];
      const Vector2& q = polygon[(i + 1) % polygon.size()];
      if (std::abs(p.y() - q.y()) < kEps && std::min(p.x(), q.x()) < mid && std::max(p.x(), q.x()) > mid) {
        ys.push_back(p.y());
      }
    }
    std::sort(ys.begin(), ys.end());
    std::vector<std::size_t> current;
    for (std::size_t k = 0; k + 1 < ys.size(); k += 2) {
      const auto same = std::find_if(open.begin(), open.end(), [&](std::size_t r) {
        return std::abs(rects[r].min_y - ys[k]) < kEps && std::abs(rects[r].max_y - ys[k + 1]) < kEps;
      });
      if (same != open.end()) {
        rects[*same].max_x = xs[s + 1];
        current.push_back(*same);
      } else {
        rects.push_back({xs[s], ys[k], xs[s + 1], ys[k + 1]});
        current.push_back(rects.size() - 1);
      }
    }
    open = current;
  }
  if (std::abs(area(rects) - std::abs(shoelace(polygon))) > 1e-6 * std::max(1.0, area(rects))) {
    throw InvalidArgument(where + ": the polygon crosses itself");
  }
  std::sort(rects.begin(), rects.end(), [](const Rect& a, const Rect& b) {
    return std::make_pair(a.min_x, a.min_y) < std::make_pair(b.min_x, b.min_y);
  });
  outline(rects, where);  // one region without holes
  return rects;
}

Rect bounds(const std::vector<Rect>& parts) {
  Rect b{1e300, 1e300, -1e300, -1e300};
  for (const Rect& r : parts) {
    b = {std::min(b.min_x, r.min_x), std::min(b.min_y, r.min_y), std::max(b.max_x, r.max_x),
         std::max(b.max_y, r.max_y)};
  }
  return b;
}

double area(const std::vector<Rect>& parts) {
  double a = 0;
  for (const Rect& r : parts) a += r.width() * r.depth();
  return a;
}

Vector2 centroid(const std::vector<Rect>& parts) {
  if (parts.size() == 1) {
    const Rect& r = parts.front();
    return Vector2(0.5 * (r.min_x + r.max_x), 0.5 * (r.min_y + r.max_y));
  }
  Vector2 sum = Vector2::Zero();
  for (const Rect& r : parts)
    sum += r.width() * r.depth() * Vector2(0.5 * (r.min_x + r.max_x), 0.5 * (r.min_y + r.max_y));
  return sum / area(parts);
}

bool contains(const std::vector<Rect>& parts, const Vector2& p, double margin) {
  for (const Rect& r : parts) {
    if (p.x() >= r.min_x + margin && p.x() <= r.max_x - margin && p.y() >= r.min_y + margin &&
        p.y() <= r.max_y - margin) {
      return true;
    }
  }
  return false;
}

int partAt(const std::vector<Rect>& parts, const Vector2& p) {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (contains({parts[i]}, p)) return static_cast<int>(i);
  }
  return -1;
}

SharedSide sharedSide(const Rect& a, const Rect& b) {
  SharedSide s;
  auto overlap = [&](double a0, double a1, double b0, double b1) {
    s.begin = std::max(a0, b0);
    s.end = std::min(a1, b1);
    return s.end - s.begin > kEps;
  };
  for (const auto& [ya, yb] : {std::pair{a.max_y, b.min_y}, std::pair{a.min_y, b.max_y}}) {
    if (std::abs(ya - yb) < kEps && overlap(a.min_x, a.max_x, b.min_x, b.max_x)) {
      s.exists = true;
      s.along_x = true;
      s.coordinate = ya;
      return s;
    }
  }
  for (const auto& [xa, xb] : {std::pair{a.max_x, b.min_x}, std::pair{a.min_x, b.max_x}}) {
    if (std::abs(xa - xb) < kEps && overlap(a.min_y, a.max_y, b.min_y, b.max_y)) {
      s.exists = true;
      s.along_x = false;
      s.coordinate = xa;
      return s;
    }
  }
  return SharedSide{};
}

SharedSide sharedSide(const std::vector<Rect>& a, const std::vector<Rect>& b) {
  // The pieces the parts share, by line; collinear touching pieces are one wall.
  std::map<std::pair<bool, long>, std::vector<SharedSide>> lines;
  for (const Rect& p : a) {
    for (const Rect& q : b) {
      const SharedSide s = sharedSide(p, q);
      if (s.exists) lines[{s.along_x, quantized(s.coordinate)}].push_back(s);
    }
  }
  SharedSide best;
  for (auto& [line, pieces] : lines) {
    std::sort(pieces.begin(), pieces.end(), [](const SharedSide& x, const SharedSide& y) { return x.begin < y.begin; });
    SharedSide wall = pieces.front();
    for (std::size_t i = 1; i <= pieces.size(); ++i) {
      if (i < pieces.size() && pieces[i].begin <= wall.end + kEps) {
        wall.end = std::max(wall.end, pieces[i].end);
        continue;
      }
      if (!best.exists || wall.length() > best.length() + kEps) best = wall;
      if (i < pieces.size()) wall = pieces[i];
    }
  }
  return best;
}

}  // namespace strata::sim
