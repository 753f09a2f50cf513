// A k-nearest-neighbour graph over a set of points (a vocabulary's words): each node's k nearest other nodes,
// nearest first. GNNS searches on it (quantizer.h).
#pragma once

#include <cstdint>
#include <vector>

#include "strata/place/descriptors.h"

namespace strata {

struct KnnGraph {
  int k = 0;                    // neighbours per node as built (a symmetrized graph has up to max_degree)
  std::vector<int> offsets{0};  // node i's neighbours are neighbours[offsets[i] .. offsets[i + 1]), nearest first
  std::vector<int> neighbours;

  int nodes() const { return static_cast<int>(offsets.size()) - 1; }
  const int* of(int node) const { return neighbours.data() + offsets[node]; }
  int degree(int node) const { return offsets[node + 1] - offsets[node]; }
};

// Exact: every pair's distance, O(n^2 d), on `threads` threads (0: all). Throws InvalidArgument unless
// 0 < k < points.rows().
KnnGraph buildKnnGraphExact(const Descriptors& points, int k, int threads = 0);

// Approximate, by NN-descent (Dong, Charikar and Li, WWW 2011): random lists, then rounds in which each node's
// neighbours are introduced to each other (a neighbour of a neighbour is likely a neighbour), until fewer than
// `delta` of the entries change in a round or `rounds` are done. Roughly n k^2 distances a round instead of n^2,
// for vocabularies too large for the exact build. Deterministic for a seed.
KnnGraph buildKnnGraphApproximate(const Descriptors& points, int k, std::uint64_t seed = 1, int rounds = 12,
                                  double delta = 0.001);

// The graph with its reverse edges added (j -> i wherever i -> j), each node's list sorted by distance and cut at
// max_degree. A directed k-NN graph can leave clusters a greedy search cannot leave; the reverse edges connect
// them (what NSG and HNSW do for the same reason).
KnnGraph withReverseEdges(const Descriptors& points, const KnnGraph& graph, int max_degree);

// Each node's list thinned to diverse directions (the relative-neighbourhood rule of NSG and HNSW): a neighbour is
// kept only when it is nearer to the node than to every neighbour kept before it, up to max_degree. Long edges
// into other clusters survive, redundant short ones go, so a greedy search computes fewer distances per step.
KnnGraph diversified(const Descriptors& points, const KnnGraph& graph, int max_degree);

}  // namespace strata
