#include "strata/place/keypoint_neighbours.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "strata/core/errors.h"
#include "strata/place/batched_search.h"
#include "strata/place/distance_kernel.h"

namespace strata {

namespace {

void checkFinite(const std::vector<Vector2>& points, const char* function, const char* which) {
  for (const Vector2& p : points) {
    if (!p.allFinite()) throw InvalidArgument(std::string(function) + ": a " + which + " keypoint is not finite");
  }
}

void checkFrame(const ImageFeatures& f, const char* which) {
  if (static_cast<Eigen::Index>(f.keypoints.size()) != f.descriptors.rows())
    throw InvalidArgument(std::string("ratioMatchesWithin: the ") + which + " frame has " +
                          std::to_string(f.keypoints.size()) + " keypoints and " +
                          std::to_string(f.descriptors.rows()) + " descriptors");
  checkFinite(f.keypoints, "ratioMatchesWithin", which);
}

// The previous points bucketed into square cells, row-major, each cell's indices ascending.
struct PointGrid {
  Vector2 origin = Vector2::Zero();
  double cell = 1;
  int cols = 1, rows = 1;
  std::vector<std::vector<int>> cells;

  // Cells of the given size, or (0) of about one point each; never more than 1024 along a side.
  PointGrid(const std::vector<Vector2>& points, double cell_size) {
    Vector2 lo = points.front(), hi = points.front();
    for (const Vector2& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const Vector2 size = (hi - lo).cwiseMax(Vector2(1e-9, 1e-9));
    if (cell_size <= 0) cell_size = std::sqrt(size.x() * size.y() / static_cast<double>(points.size()));
    cell = std::max(cell_size, size.maxCoeff() / 1024);
    origin = lo;
    cols = std::max(1, static_cast<int>(size.x() / cell) + 1);
    rows = std::max(1, static_cast<int>(size.y() / cell) + 1);
    cells.assign(static_cast<std::size_t>(cols) * rows, {});
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto [c, r] = at(points[i]);
      cells[static_cast<std::size_t>(r) * cols + c].push_back(static_cast<int>(i));
    }
  }
  // The cell of p, clamped to the grid (as a double: a query far outside it has no int cell index).
  std::pair<int, int> at(const Vector2& p) const {
    const double c = std::floor((p.x() - origin.x()) / cell), r = std::floor((p.y() - origin.y()) / cell);
    return {static_cast<int>(std::clamp(c, 0.0, cols - 1.0)), static_cast<int>(std::clamp(r, 0.0, rows - 1.0))};
  }
};

}  // namespace

std::vector<int> nearestKeypoints(const std::vector<Vector2>& queries, const std::vector<Vector2>& previous) {
  checkFinite(queries, "nearestKeypoints", "query");
  checkFinite(previous, "nearestKeypoints", "previous");
  std::vector<int> out(queries.size(), -1);
  if (previous.empty()) return out;
  const PointGrid grid(previous, 0);
  for (std::size_t q = 0; q < queries.size(); ++q) {
    const Vector2& p = queries[q];
    const auto [qc, qr] = grid.at(p);
    double best = std::numeric_limits<double>::infinity();
    int best_index = -1;
    const int max_ring = std::max(grid.cols, grid.rows);
    for (int ring = 0; ring <= max_ring; ++ring) {
      // A point in this ring or beyond lies ring - 1 cells or more past the query's (clamped) cell along one axis.
      if (best_index >= 0 && (ring - 1) * grid.cell > best) break;
      for (int r = qr - ring; r <= qr + ring; ++r) {
        if (r < 0 || r >= grid.rows) continue;
        const bool edge_row = r == qr - ring || r == qr + ring;
        for (int c = qc - ring; c <= qc + ring; c += (edge_row || ring == 0) ? 1 : 2 * ring) {
          if (c < 0 || c >= grid.cols) continue;
          for (int i : grid.cells[static_cast<std::size_t>(r) * grid.cols + c]) {
            const double d = (previous[static_cast<std::size_t>(i)] - p).norm();
            if (d < best || (d == best && i < best_index)) {
              best = d;
              best_index = i;
            }
          }
        }
      }
    }
    out[q] = best_index;
  }
  return out;
}

RatioMatches ratioMatchesWithin(const ImageFeatures& query, const ImageFeatures& previous, double radius, float ratio) {
  if (!(radius > 0)) throw InvalidArgument("ratioMatchesWithin: the radius must be positive");
  if (query.descriptors.cols() != previous.descriptors.cols() && previous.descriptors.rows() > 0)
    throw InvalidArgument("ratioMatchesWithin: the two frames' descriptors differ in dimension");
  checkFrame(query, "query");
  checkFrame(previous, "previous");
  RatioMatches out{std::vector<int>(query.keypoints.size(), -1), std::vector<int>(query.keypoints.size(), -1)};
  if (previous.keypoints.empty()) return out;
  // The squared Euclidean distance is the Hamming distance itself for bit vectors (as ratioMatches).
  const float squared_ratio = query.kind == DescriptorKind::Binary ? ratio : ratio * ratio;
  const double r2 = radius * radius;
  const PointGrid grid(previous.keypoints, radius);
  // The quantizer's SIMD kernel: the matching costs a few distances per feature, as the search does.
  const SquaredDistanceKernel distance = fastestSquaredDistance();
  const int dimension = static_cast<int>(query.descriptors.cols());
  for (std::size_t q = 0; q < query.keypoints.size(); ++q) {
    const Vector2& p = query.keypoints[q];
    const auto [qc, qr] = grid.at(p);
    float first = std::numeric_limits<float>::infinity(), second = first;
    int best = -1;
    for (int r = std::max(0, qr - 1); r <= std::min(grid.rows - 1, qr + 1); ++r) {
      for (int c = std::max(0, qc - 1); c <= std::min(grid.cols - 1, qc + 1); ++c) {
        for (int i : grid.cells[static_cast<std::size_t>(r) * grid.cols + c]) {
          if ((previous.keypoints[static_cast<std::size_t>(i)] - p).squaredNorm() > r2) continue;
          const float d = distance(query.descriptors.row(static_cast<Eigen::Index>(q)).data(),
                                   previous.descriptors.row(i).data(), dimension);
          if (d < first || (d == first && i < best)) {
            second = first;
            first = d;
            best = i;
          } else if (d < second) {
            second = d;
          }
        }
      }
    }
    out.nearest[q] = best;
    if (std::isfinite(second) && first < squared_ratio * second) out.match[q] = best;  // two in the window or more
  }
  return out;
}

}  // namespace strata
