// A k-nearest-neighbour graph over a set of points (a vocabulary's words): each node's k nearest other nodes,
// nearest first. GNNS searches on it (quantizer.h).
#pragma once

#include <vector>

#include "strata/place/descriptors.h"

namespace strata {

struct KnnGraph {
  int k = 0;
  std::vector<int> neighbours;  // node i's k neighbours at [i * k, (i + 1) * k), nearest first

  int nodes() const { return k > 0 ? static_cast<int>(neighbours.size()) / k : 0; }
  const int* of(int node) const { return neighbours.data() + static_cast<std::size_t>(node) * k; }
};

// Exact: every pair's distance, O(n^2 d), on `threads` threads (0: all). Throws InvalidArgument unless
// 0 < k < points.rows().
KnnGraph buildKnnGraphExact(const Descriptors& points, int k, int threads = 0);

}  // namespace strata
