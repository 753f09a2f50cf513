#include "strata/mapping/free_space.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>

#include <opencv2/imgproc.hpp>

#include "extent.h"
#include "strata/core/errors.h"

namespace strata {
namespace {

constexpr int kMaxGridCells = 4000 * 4000;  // a floor larger than 400 x 400 m at 0.1 m is refused, not allocated
constexpr int kMinObstacleHits = 2;         // scan endpoints in a cell before it is an obstacle
constexpr double kMaxStairStep = 2.0;       // [m] farther between two keyframes on the stairs is a gap, not a walk
// A cell's occupancy as log-odds, updated once per keyframe in the keyframes' order and clamped (OctoMap's sensor
// model, Hornung et al. 2013: a hit 0.7, a pass 0.4, clamped to [0.12, 0.97], its default bounds rounded). The clamp is
// what lets a cell change its mind: however long a person stood in it, about nine keyframes whose rays pass through
// it after the person left make it free again.
const float kHitLogOdds = static_cast<float>(std::log(0.7 / 0.3));
const float kPassLogOdds = static_cast<float>(std::log(0.4 / 0.6));
const float kMinLogOdds = static_cast<float>(std::log(0.12 / 0.88));
const float kMaxLogOdds = static_cast<float>(std::log(0.97 / 0.03));

// Labels joined into groups, each relabelled to its root (b's group joins a's).
class LabelUnion {
 public:
  void join(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent_[b] = a;
  }
  void relabel(cv::Mat& labels) {
    if (parent_.empty()) return;
    std::map<int, int> root;  // resolved before the parallel pass, which only reads it
    for (const auto& entry : parent_) root[entry.first] = find(entry.first);
    labels.forEach<int>([&](int& l, const int*) {
      const auto it = root.find(l);
      if (it != root.end()) l = it->second;
    });
  }

 private:
  int find(int x) {
    const auto it = parent_.find(x);
    if (it == parent_.end() || it->second == x) return x;
    return it->second = find(it->second);
  }
  std::map<int, int> parent_;
};

// The grid over all the scans' reach: world (x, y) -> (column, row).
struct Grid {
  Vector2 origin = Vector2::Zero();  // world x-y of cell (0, 0)'s corner
  double cell = 0.1;
  int cols = 0, rows = 0;
  cv::Point at(const Vector2& p) const {
    return {static_cast<int>(std::floor((p.x() - origin.x()) / cell)),
            static_cast<int>(std::floor((p.y() - origin.y()) / cell))};
  }
  Vector2 centre(int col, int row) const { return origin + cell * Vector2(col + 0.5, row + 0.5); }
};

// Each scan's free polygon (one vertex per azimuth bin) in the world.
std::vector<std::vector<Vector2>> scanPolygons(const std::vector<SE3>& poses, const std::vector<FreeSpaceScan>& scans,
                                               double cell, std::vector<std::vector<Vector2>>* obstacles) {
  std::vector<std::vector<Vector2>> polygons;
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const FreeSpaceScan& s = scans[k];
    const int bins = static_cast<int>(s.range.size());
    std::vector<Vector2> polygon, hits;
    const Vector3 o3 = poses[k] * Vector3(s.origin.x(), s.origin.y(), 0);
    const Vector2 o = o3.head<2>();
    for (int b = 0; b < bins; ++b) {
      const double a = -M_PI + (b + 0.5) * 2 * M_PI / bins;
      const Vector3 dir = poses[k].rotation() * Vector3(std::cos(a), std::sin(a), 0);
      const Vector2 d = dir.head<2>().normalized();
      const float r = s.range[static_cast<std::size_t>(b)];
      // A ray that ended at an obstacle is free until a cell short of it, so that the fills of two rooms never meet
      // inside the wall between them (they meet only where the rays passed: doors).
      polygon.push_back(o + std::max(0.0, std::abs(r) - (r > 0 ? cell : 0.0)) * d);
      if (r > 0) hits.push_back(o + r * d);
    }
    polygons.push_back(polygon);
    obstacles->push_back(hits);
  }
  return polygons;
}

Grid gridOver(const std::vector<std::vector<Vector2>>& polygons, double cell) {
  Vector2 lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& polygon : polygons) {
    for (const Vector2& p : polygon) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  Grid g;
  g.cell = cell;
  g.origin = lo - Vector2(2 * cell, 2 * cell);
  g.cols = static_cast<int>(std::ceil((hi.x() - g.origin.x()) / cell)) + 2;
  g.rows = static_cast<int>(std::ceil((hi.y() - g.origin.y()) / cell)) + 2;
  if (!(g.cols > 0 && g.rows > 0) || static_cast<double>(g.cols) * g.rows > kMaxGridCells) {
    throw InvalidArgument("segmentFreeSpace: the scans span more than a floor can (" + std::to_string(g.cols) + " x " +
                          std::to_string(g.rows) + " cells)");
  }
  return g;
}

// How many cells thick a wall segment is drawn.
int wallCells(const Grid& g, const FreeSpaceOptions& o) {
  return std::max(1, static_cast<int>(std::lround(2 * o.wall_half_width / g.cell)) + 1);
}

// Whether the cell at `p` (in the box's frame) and its eight neighbours are all inside the fill: the fill eroded by
// one cell, the box's outside counting as outside the fill.
bool insideWithoutEdge(const cv::Mat& fill, cv::Point p) {
  if (p.x < 1 || p.y < 1 || p.x + 1 >= fill.cols || p.y + 1 >= fill.rows) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    const std::uint8_t* row = fill.ptr<std::uint8_t>(p.y + dy);
    if (!row[p.x - 1] || !row[p.x] || !row[p.x + 1]) return false;
  }
  return true;
}

// The occupancy of the cells with kMinObstacleHits scan endpoints or more, the only ones whose occupancy decides
// anything (a few per cent of the grid), so that a revision costs the scans' fills and not a pass over each scan's
// box per keyframe.
class ObstacleOccupancy {
 public:
  explicit ObstacleOccupancy(const cv::Mat& hit_count) : by_row_(static_cast<std::size_t>(hit_count.rows)) {
    for (int row = 0; row < hit_count.rows; ++row) {
      const std::uint16_t* counts = hit_count.ptr<std::uint16_t>(row);
      for (int col = 0; col < hit_count.cols; ++col) {
        if (counts[col] < kMinObstacleHits) continue;
        by_row_[static_cast<std::size_t>(row)].emplace_back(col, static_cast<int>(cells_.size()));
        cells_.emplace_back(col, row);
      }
    }
    log_odds_.assign(cells_.size(), 0.0f);
    hit_by_.assign(cells_.size(), -1);
  }

  // Keyframe k's scan: `hits` its endpoints' cells, `fill` its free polygon drawn over `box`. Passed are the fill's
  // cells without its edge (which runs along the walls the rays grazed, and would free their cells) and without the
  // cells this scan hit.
  void update(int k, const std::vector<cv::Point>& hits, const cv::Mat& fill, const cv::Rect& box) {
    for (const cv::Point& c : hits) {
      const int i = indexOf(c);
      if (i >= 0) hit_by_[static_cast<std::size_t>(i)] = k;
    }
    for (int y = box.y; y < box.y + box.height; ++y) {
      const auto& row = by_row_[static_cast<std::size_t>(y)];
      for (auto it = std::lower_bound(row.begin(), row.end(), std::make_pair(box.x, -1));
           it != row.end() && it->first < box.x + box.width; ++it) {
        const auto i = static_cast<std::size_t>(it->second);
        float& v = log_odds_[i];
        if (hit_by_[i] == k) v += kHitLogOdds;
        else if (insideWithoutEdge(fill, cv::Point(it->first, y) - box.tl())) v += kPassLogOdds;
        else continue;
        v = std::min(std::max(v, kMinLogOdds), kMaxLogOdds);
      }
    }
  }

  // Clears from `mask` the cells still more likely occupied than free.
  void clearOccupied(cv::Mat& mask) const {
    for (std::size_t i = 0; i < cells_.size(); ++i) {
      if (log_odds_[i] > 0) mask.at<std::uint8_t>(cells_[i]) = 0;
    }
  }

 private:
  int indexOf(cv::Point c) const {
    const auto& row = by_row_[static_cast<std::size_t>(c.y)];
    const auto it = std::lower_bound(row.begin(), row.end(), std::make_pair(c.x, -1));
    return it != row.end() && it->first == c.x ? it->second : -1;
  }

  std::vector<std::vector<std::pair<int, int>>> by_row_;  // per grid row: (column, index), columns ascending
  std::vector<cv::Point> cells_;                          // by index
  std::vector<float> log_odds_;                           // by index
  std::vector<int> hit_by_;                               // by index: the last keyframe whose scan ended in it
};

// Cells seen free by min_free_hits scans and not an obstacle, as a 0/255 mask (the walls not yet drawn). An obstacle
// is a cell with kMinObstacleHits scan endpoints whose occupancy is still above one half after the last keyframe: a
// person who stood and walked on leaves no obstacle where the later rays passed.
cv::Mat seenFree(const Grid& g, const std::vector<std::vector<Vector2>>& polygons,
                 const std::vector<std::vector<Vector2>>& obstacles, const FreeSpaceOptions& o) {
  const cv::Rect whole(0, 0, g.cols, g.rows);
  std::vector<std::vector<cv::Point>> hits(polygons.size());
  cv::Mat hit_count(g.rows, g.cols, CV_16U, cv::Scalar(0));
  for (std::size_t k = 0; k < polygons.size(); ++k) {
    for (const Vector2& h : obstacles[k]) {
      const cv::Point c = g.at(h);
      if (!whole.contains(c)) continue;
      hits[k].push_back(c);
      ++hit_count.at<std::uint16_t>(c);
    }
  }
  ObstacleOccupancy occupancy(hit_count);
  cv::Mat free_count(g.rows, g.cols, CV_16U, cv::Scalar(0));
  for (std::size_t k = 0; k < polygons.size(); ++k) {
    std::vector<cv::Point> pts;
    for (const Vector2& p : polygons[k]) pts.push_back(g.at(p));
    // Only the scan's bounding box is drawn and counted: a keyframe costs its own area, not the floor's.
    cv::Rect box = cv::boundingRect(pts) & whole;
    if (!hits[k].empty()) box |= cv::boundingRect(hits[k]);
    if (box.empty()) continue;
    cv::Mat fill(box.size(), CV_8U, cv::Scalar(0));
    cv::fillPoly(fill, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(1), cv::LINE_8, 0, -box.tl());
    cv::Mat counted = free_count(box);
    cv::add(counted, fill, counted, cv::noArray(), CV_16U);
    occupancy.update(static_cast<int>(k), hits[k], fill, box);
  }
  cv::Mat mask = free_count >= o.min_free_hits;
  occupancy.clearOccupied(mask);
  return mask;
}

// The pieces of the walls to draw, in grid cells: each wall's segment without the stretches the scans saw through
// for longer than max_door_width (a plane's extent spans all its patches, so the wall of a row of rooms continues
// across the corridor between two rows; a door's stretch is shorter and stays drawn, closing the door).
std::vector<std::pair<cv::Point, cv::Point>> wallPieces(const Grid& g, const cv::Mat& free,
                                                        const std::vector<WallSegment>& walls,
                                                        const FreeSpaceOptions& o) {
  std::vector<std::pair<cv::Point, cv::Point>> pieces;
  for (const WallSegment& w : walls) {
    std::vector<cv::Point> cells;
    for (cv::LineIterator it(free, g.at(w.a), g.at(w.b), 8); cells.size() < static_cast<std::size_t>(it.count); ++it)
      cells.push_back(it.pos());
    const auto is_free = [&](std::size_t i) { return i < cells.size() && free.at<std::uint8_t>(cells[i]) != 0; };
    std::size_t start = 0;  // of the piece being drawn
    for (std::size_t i = 0; i < cells.size();) {
      if (!is_free(i)) {
        ++i;
        continue;
      }
      // A stretch seen through, across specks (a person, a stray hit) of up to kSpeck cells.
      constexpr std::size_t kSpeck = 2;
      std::size_t end = i;
      for (std::size_t gap = 0; end < cells.size() && gap <= kSpeck;) {
        if (is_free(end + gap)) end += gap + 1, gap = 0;
        else ++gap;
      }
      const cv::Point span = cells[end - 1] - cells[i];  // a diagonal line's cells are farther apart than a cell
      if ((std::hypot(span.x, span.y) + 1) * g.cell > o.max_door_width) {
        if (i > start) pieces.emplace_back(cells[start], cells[i - 1]);
        start = end;
      }
      i = end;
    }
    if (start < cells.size()) pieces.emplace_back(cells[start], cells.back());
  }
  return pieces;
}

// `pieces` drawn into a mask, `extra` cells thicker than a wall on either side.
void drawWalls(cv::Mat& mask, const std::vector<std::pair<cv::Point, cv::Point>>& pieces, const Grid& g,
               const FreeSpaceOptions& o, int extra, std::uint8_t value) {
  for (const auto& [a, b] : pieces) cv::line(mask, a, b, cv::Scalar(value), wallCells(g, o) + 2 * extra, cv::LINE_8);
}

// Furniture and the floor it hides: each patch of cells in no region and not wall (obstacles, floor never seen,
// and the specks of floor seen between a table's legs, too small to be regions), no larger than max_clutter_area
// and touching one region only, is that region's (so a room's outline runs along its walls, not around the
// cabinet against one).
void absorbClutter(cv::Mat& labels, const cv::Mat& structure, const Grid& g, const FreeSpaceOptions& o) {
  cv::Mat clutter = (labels <= 0) & (structure == 0), patches;
  const int n = cv::connectedComponents(clutter, patches, 4, CV_32S);
  std::vector<int> owner(static_cast<std::size_t>(n), 0), cells(static_cast<std::size_t>(n), 0);
  const cv::Point steps[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int p = patches.at<int>(r, c);
      if (p <= 0) continue;
      ++cells[static_cast<std::size_t>(p)];
      for (const cv::Point& s : steps) {
        const cv::Point q(c + s.x, r + s.y);
        if (q.x < 0 || q.y < 0 || q.x >= labels.cols || q.y >= labels.rows) {
          owner[static_cast<std::size_t>(p)] = -1;  // reaches the grid's edge: outside
          continue;
        }
        const int l = labels.at<int>(q);
        int& o_p = owner[static_cast<std::size_t>(p)];
        if (l > 0 && o_p == 0) o_p = l;
        else if (l > 0 && o_p != l) o_p = -1;
      }
    }
  }
  const double max_cells = o.max_clutter_area / (g.cell * g.cell);
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int p = patches.at<int>(r, c);
      if (p > 0 && owner[static_cast<std::size_t>(p)] > 0 && cells[static_cast<std::size_t>(p)] <= max_cells) {
        labels.at<int>(r, c) = owner[static_cast<std::size_t>(p)];
      }
    }
  }
}

// Labels the free cells (4-connected components), cutting a component at passages narrower than a door: cells whose
// distance to the nearest non-free cell exceeds door_width / 2 form cores; each component with two or more large
// cores is shared among them by a flood from the cores (nearest first).
// Each cell's distance [m] to the edge of its own region, furniture absorbed: a room's width is that of its floor,
// not of the gaps between its tables (a furnished office would otherwise be as narrow as a corridor).
cv::Mat regionDistance(const cv::Mat& labels, const Grid& g) {
  cv::Mat inside(labels.rows, labels.cols, CV_8U, cv::Scalar(0));
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int l = labels.at<int>(r, c);
      const bool edge = (r > 0 && labels.at<int>(r - 1, c) != l) || (c > 0 && labels.at<int>(r, c - 1) != l) ||
                        (r + 1 < labels.rows && labels.at<int>(r + 1, c) != l) ||
                        (c + 1 < labels.cols && labels.at<int>(r, c + 1) != l);
      inside.at<std::uint8_t>(r, c) = l > 0 && !edge ? 255 : 0;
    }
  }
  cv::Mat distance;
  cv::distanceTransform(inside, distance, cv::DIST_L2, cv::DIST_MASK_5);
  return distance * static_cast<float>(g.cell);
}

cv::Mat labelRegions(const cv::Mat& mask, const Grid& g, const FreeSpaceOptions& o, cv::Mat* distance) {
  cv::distanceTransform(mask, *distance, cv::DIST_L2, cv::DIST_MASK_5);
  *distance *= static_cast<float>(g.cell);
  cv::Mat cores = *distance > 0.5 * o.door_width, core_labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(cores, core_labels, stats, centroids, 8, CV_32S);
  const int min_core_cells = std::max(1, static_cast<int>(0.05 * o.min_area / (g.cell * g.cell)));
  cv::Mat labels(mask.size(), CV_32S, cv::Scalar(0));
  std::queue<cv::Point> frontier;
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      const int l = core_labels.at<int>(r, c);
      if (l > 0 && stats.at<int>(l, cv::CC_STAT_AREA) >= min_core_cells) {
        labels.at<int>(r, c) = l;
        frontier.push({c, r});
      }
    }
  }
  // Grow the cores over the free cells, breadth first (a door's cells go to the side that reaches them first).
  const cv::Point steps[] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  while (!frontier.empty()) {
    const cv::Point p = frontier.front();
    frontier.pop();
    for (const cv::Point& s : steps) {
      const cv::Point q = p + s;
      if (q.x < 0 || q.y < 0 || q.x >= mask.cols || q.y >= mask.rows) continue;
      if (!mask.at<std::uint8_t>(q) || labels.at<int>(q) != 0) continue;
      labels.at<int>(q) = labels.at<int>(p);
      frontier.push(q);
    }
  }
  // Free cells no core reached (narrow places: closets full of furniture, passages) keep their own components.
  cv::Mat rest = mask & (labels == 0), rest_labels;
  const int m = cv::connectedComponents(rest, rest_labels, 4, CV_32S);
  for (int r = 0; r < mask.rows; ++r) {
    for (int c = 0; c < mask.cols; ++c) {
      if (rest_labels.at<int>(r, c) > 0) labels.at<int>(r, c) = n + rest_labels.at<int>(r, c);
    }
  }
  (void)m;
  return labels;
}

// Two neighbouring labels whose common boundary spans more than a door (the diagonal of the box around the cells
// where they touch, so that a ragged boundary across a door still measures the door) are one room: a wide opening
// within it.
void mergeWideOpenings(cv::Mat& labels, const Grid& g, const FreeSpaceOptions& o) {
  std::map<std::pair<int, int>, cv::Rect> contact;  // label pair -> box of the cells where they touch
  for (int r = 0; r + 1 < labels.rows; ++r) {
    for (int c = 0; c + 1 < labels.cols; ++c) {
      const int a = labels.at<int>(r, c);
      for (const int b : {labels.at<int>(r, c + 1), labels.at<int>(r + 1, c)}) {
        if (a <= 0 || b <= 0 || a == b) continue;
        const auto key = std::make_pair(std::min(a, b), std::max(a, b));
        const auto it = contact.find(key);
        if (it == contact.end()) contact.emplace(key, cv::Rect(c, r, 1, 1));
        else it->second |= cv::Rect(c, r, 1, 1);
      }
    }
  }
  LabelUnion joined;
  for (const auto& [pair, box] : contact) {
    if (std::hypot(box.width, box.height) * g.cell > o.door_width) joined.join(pair.first, pair.second);
  }
  joined.relabel(labels);
}

// A region the robot never stood in that a flight of stairs passes over (the stairwell's opening, seen from this
// floor: the free space ends at its edge, or at hits on the flight below) is part of the stairwell: of the region
// next to it along the flight. A region it stood in is floor, and stays a room of its own.
void mergeStairOpenings(cv::Mat& labels, const Grid& g, const std::vector<SE3>& poses,
                        const std::vector<std::vector<Vector2>>& flights) {
  const cv::Rect whole(0, 0, labels.cols, labels.rows);
  std::set<int> stood;
  for (const SE3& pose : poses) {
    const cv::Point c = g.at(pose.translation().head<2>());
    if (whole.contains(c)) stood.insert(labels.at<int>(c));
  }
  LabelUnion joined;
  for (const std::vector<Vector2>& flight : flights) {
    int previous = 0;  // the last region the flight passed over
    for (std::size_t i = 1; i < flight.size(); ++i) {
      if ((flight[i] - flight[i - 1]).norm() > kMaxStairStep) {
        previous = 0;
        continue;
      }
      cv::LineIterator it(labels, g.at(flight[i - 1]), g.at(flight[i]), 8);
      for (int n = 0; n < it.count; ++n, ++it) {
        const int l = labels.at<int>(it.pos());
        if (l <= 0) continue;
        if (previous > 0 && l != previous && (!stood.count(l) || !stood.count(previous))) joined.join(previous, l);
        previous = l;
      }
    }
  }
  joined.relabel(labels);
}

// A region smaller than a room (a strip behind a table, a corner cut off by furniture) is the neighbour's it touches
// most; one that touches no larger region is no region.
void mergeSmallRegions(cv::Mat& labels, const Grid& g, const FreeSpaceOptions& o) {
  std::map<int, int> cells;
  std::map<std::pair<int, int>, int> contact;  // (small, other) -> cells where they touch
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int a = labels.at<int>(r, c);
      if (a > 0) ++cells[a];
      if (r + 1 >= labels.rows || c + 1 >= labels.cols || a <= 0) continue;
      for (const int b : {labels.at<int>(r, c + 1), labels.at<int>(r + 1, c)}) {
        if (b > 0 && b != a) ++contact[{a, b}], ++contact[{b, a}];
      }
    }
  }
  const double min_cells = o.min_area / (g.cell * g.cell);
  std::map<int, int> into;
  for (const auto& [label, n] : cells) {
    if (n >= min_cells) continue;
    int best = 0, most = 0;
    for (const auto& [pair, k] : contact) {
      if (pair.first == label && k > most && cells[pair.second] >= min_cells) best = pair.second, most = k;
    }
    into[label] = best;  // 0 when it touches no room: then it is no region, but clutter
  }
  if (into.empty()) return;
  labels.forEach<int>([&](int& l, const int*) {
    const auto it = into.find(l);
    if (it != into.end()) l = it->second;
  });
}

// The outline through the cells just outside the region where they are walls or obstacles (so the outline runs
// along the walls' faces, not half a cell inside them).
std::vector<Vector2> outlineOf(const cv::Mat& labels, int label, const Grid& g, double tolerance) {
  const cv::Mat region = labels == label;
  // Notches narrower than kNotch (furniture against a wall whose patch the walls did not close off) are filled
  // first, then the outline steps one cell out onto the walls.
  constexpr double kNotch = 0.8;  // [m]
  const int k = 2 * static_cast<int>(std::lround(0.5 * kNotch / g.cell)) + 1;
  cv::Mat grown;
  cv::morphologyEx(region, grown, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  cv::dilate(grown, grown, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)));
  grown &= region | (labels <= 0);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(grown, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  if (contours.empty()) return {};
  const auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return cv::contourArea(a) < cv::contourArea(b);
  });
  std::vector<cv::Point> simple;
  cv::approxPolyDP(*largest, simple, tolerance / g.cell, true);
  std::vector<Vector2> out;
  for (const cv::Point& p : simple) out.push_back(g.centre(p.x, p.y));
  return detail::counterClockwise(out);
}

// The lidar's height above the floor, from the scan's lowest points (the floor, which downward beams hit far and
// wide); 0 when the scan has no point below the lidar.
double estimatedFloorBelow(const std::vector<Eigen::Vector3f>& scan, const SE3& T_body_lidar) {
  constexpr double kLowestShare = 0.02;
  const double z0 = T_body_lidar.translation().z();
  std::vector<double> depth;
  for (const Eigen::Vector3f& p : scan) {
    if (!p.allFinite()) continue;
    const double d = z0 - (T_body_lidar * p.cast<double>()).z();
    if (d > 0) depth.push_back(d);
  }
  if (depth.empty()) return 0;
  const std::size_t rank = std::min(depth.size() - 1, static_cast<std::size_t>((1 - kLowestShare) * depth.size()));
  std::nth_element(depth.begin(), depth.begin() + static_cast<std::ptrdiff_t>(rank), depth.end());
  return depth[rank];
}

}  // namespace

FreeSpaceScan summarizeScan(const std::vector<Eigen::Vector3f>& scan, const SE3& T_body_lidar, double floor_below,
                            const FreeSpaceOptions& o) {
  FreeSpaceScan s;
  const Vector3 origin = T_body_lidar.translation();
  if (!(floor_below > 0)) floor_below = estimatedFloorBelow(scan, T_body_lidar);
  s.origin = origin.head<2>();
  const int bins = o.azimuth_bins;
  // Per bin: how far points were seen (floor, ceiling), the nearest point in the band (an obstacle), and the nearest
  // place a beam went through the floor's level (a drop: a stairwell's opening seen from above).
  std::vector<float> free(static_cast<std::size_t>(bins), 0.f), blocked(free), drop(free);
  const auto nearer = [](float& slot, double r) {
    slot = slot > 0 ? std::min(slot, static_cast<float>(r)) : static_cast<float>(r);
  };
  for (const Eigen::Vector3f& p : scan) {
    if (!p.allFinite()) continue;
    const Vector3 q = T_body_lidar * p.cast<double>();
    const Vector2 v = q.head<2>() - s.origin;
    const double r = std::min(v.norm(), o.max_range);
    if (r <= 0) continue;
    const double height = q.z() - origin.z() + floor_below;
    const int b = std::clamp(static_cast<int>((std::atan2(v.y(), v.x()) + M_PI) / (2 * M_PI) * bins), 0, bins - 1);
    const std::size_t i = static_cast<std::size_t>(b);
    if (height >= o.band_low && height <= o.band_high) {
      nearer(blocked[i], r);
    } else if (height < -o.drop_depth) {
      // A beam that returns from d below the floor, the lidar h above it, went through the floor's level r h / (h + d)
      // away: there is a hole in the floor there, whatever the beam met beyond it.
      nearer(drop[i], r * floor_below / (floor_below - height));
    } else {
      free[i] = std::max(free[i], static_cast<float>(r));
    }
  }
  s.range.resize(static_cast<std::size_t>(bins));
  // Positive: free up to an obstacle, or to the edge of a drop (which ends the floor as a wall does); negative: free
  // as far as seen, nothing in the way.
  for (std::size_t i = 0; i < s.range.size(); ++i) {
    const bool drop_first = drop[i] > 0 && (blocked[i] <= 0 || drop[i] < blocked[i]);
    s.range[i] = drop_first ? drop[i] : blocked[i] > 0 ? blocked[i] : -free[i];
  }
  return s;
}

std::vector<FreeSpaceRegion> segmentFreeSpace(const std::vector<SE3>& poses, const std::vector<FreeSpaceScan>& scans,
                                              const std::vector<WallSegment>& walls, const FreeSpaceOptions& o,
                                              const std::vector<std::vector<Vector2>>& flights) {
  if (poses.size() != scans.size()) throw InvalidArgument("segmentFreeSpace: one pose per scan");
  if (scans.empty()) return {};
  std::vector<std::vector<Vector2>> obstacles;
  const std::vector<std::vector<Vector2>> polygons = scanPolygons(poses, scans, o.cell, &obstacles);
  const Grid g = gridOver(polygons, o.cell);
  cv::Mat mask = seenFree(g, polygons, obstacles, o);
  const auto pieces = wallPieces(g, mask, walls, o);
  drawWalls(mask, pieces, g, o, 0, 0);
  // The walls one cell thicker on either side, for the hits on their faces.
  cv::Mat structure(g.rows, g.cols, CV_8U, cv::Scalar(0));
  drawWalls(structure, pieces, g, o, 1, 255);
  cv::Mat distance;
  cv::Mat labels = labelRegions(mask, g, o, &distance);
  mergeWideOpenings(labels, g, o);
  mergeStairOpenings(labels, g, poses, flights);
  mergeSmallRegions(labels, g, o);
  absorbClutter(labels, structure, g, o);
  distance = regionDistance(labels, g);
  std::map<int, FreeSpaceRegion> regions;
  std::map<int, float> deepest;
  for (int r = 0; r < labels.rows; ++r) {
    for (int c = 0; c < labels.cols; ++c) {
      const int l = labels.at<int>(r, c);
      if (l <= 0) continue;
      FreeSpaceRegion& region = regions[l];
      region.area += g.cell * g.cell;
      if (distance.at<float>(r, c) > deepest[l]) {
        deepest[l] = distance.at<float>(r, c);
        region.inside = g.centre(c, r);
        region.clearance = deepest[l];
      }
    }
  }
  std::vector<FreeSpaceRegion> out;
  for (auto& [label, region] : regions) {
    if (region.area < o.min_area) continue;
    region.outline = outlineOf(labels, label, g, o.outline_tolerance);
    if (region.outline.size() >= 3) out.push_back(region);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const FreeSpaceRegion& a, const FreeSpaceRegion& b) { return a.area > b.area; });
  return out;
}

}  // namespace strata
