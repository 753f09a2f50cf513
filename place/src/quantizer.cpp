#include "strata/place/quantizer.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {
namespace {

// Distances already computed for the current query (so revisits cost nothing), per thread.
struct Visited {
  std::vector<std::uint32_t> stamp;
  std::vector<float> distance;
  std::uint32_t generation = 0;

  void start(std::size_t n) {
    if (stamp.size() != n) {
      stamp.assign(n, 0);
      distance.assign(n, 0);
      generation = 0;
    }
    if (++generation == 0) {  // wrapped: forget everything
      std::fill(stamp.begin(), stamp.end(), 0);
      generation = 1;
    }
  }
};

}  // namespace

Quantized LinearScanQuantizer::quantize(const float* descriptor, const QuantizeHint&) const {
  Quantized out;
  out.squared_distance = std::numeric_limits<float>::infinity();
  const int dim = static_cast<int>(words_.cols());
  for (Eigen::Index w = 0; w < words_.rows(); ++w) {
    const float d = squaredDistance(descriptor, words_.row(w).data(), dim);
    if (d < out.squared_distance) {
      out.squared_distance = d;
      out.word = static_cast<int>(w);
    }
  }
  out.distance_computations = static_cast<int>(words_.rows());
  return out;
}

GnnsQuantizer::GnnsQuantizer(const Descriptors& words, const KnnGraph& graph, GnnsOptions options)
    : words_(words), graph_(graph), options_(options) {
  if (words.rows() == 0) throw InvalidArgument("GNNS: the vocabulary has no words");
  if (graph.nodes() != words.rows()) {
    throw InvalidArgument("GNNS: the graph has " + std::to_string(graph.nodes()) + " nodes for " +
                          std::to_string(words.rows()) + " words");
  }
  if (options.restarts < 1 || options.steps < 1 || options.expansions < 1 || options.seeded_restarts < 1 ||
      options.pool < 1 || options.seeded_pool < 0 || options.weak_seed_pool < 0) {
    throw InvalidArgument("GNNS: restarts, steps, expansions, seeded restarts and pool must be positive");
  }
}

Quantized GnnsQuantizer::quantize(const float* descriptor, const QuantizeHint& hint) const {
  thread_local Visited visited;
  const std::size_t n = static_cast<std::size_t>(words_.rows());
  visited.start(n);
  const int dim = static_cast<int>(words_.cols());
  Quantized out;
  out.squared_distance = std::numeric_limits<float>::infinity();
  auto distanceTo = [&](int w) {
    if (visited.stamp[w] != visited.generation) {
      visited.stamp[w] = visited.generation;
      visited.distance[w] = squaredDistance(descriptor, words_.row(w).data(), dim);
      ++out.distance_computations;
    }
    return visited.distance[w];
  };
  const bool seeded = hint.start_word >= 0 && static_cast<std::size_t>(hint.start_word) < n;
  const int restarts = seeded ? options_.seeded_restarts : options_.restarts;
  // The pool: the nearest words seen in this descent, sorted by distance, with whether each was expanded.
  struct Entry {
    float d;
    int word;
    bool expanded;
  };
  std::vector<Entry> pool;
  const int seeded_pool = hint.weak ? options_.weak_seed_pool : options_.seeded_pool;
  const std::size_t pool_size = static_cast<std::size_t>(seeded && seeded_pool > 0 ? seeded_pool : options_.pool);
  auto offer = [&](int w, float d) {
    if (pool.size() == pool_size && d >= pool.back().d) return;
    const auto at = std::upper_bound(pool.begin(), pool.end(), d, [](float x, const Entry& e) { return x < e.d; });
    pool.insert(at, {d, w, false});
    if (pool.size() > pool_size) pool.pop_back();
  };
  for (int r = 0; r < restarts; ++r) {
    const int start = seeded && r == 0 ? hint.start_word : static_cast<int>(splitMix64(hint.seed * 1000003ULL + r) % n);
    pool.clear();
    offer(start, distanceTo(start));
    for (int t = 0; t < options_.steps; ++t) {
      const auto next = std::find_if(pool.begin(), pool.end(), [](const Entry& e) { return !e.expanded; });
      if (next == pool.end()) break;  // every word of the pool expanded: a local minimum
      next->expanded = true;
      const int* nb = graph_.of(next->word);
      const int expansions = std::min(options_.expansions, graph_.degree(next->word));
      for (int e = 0; e < expansions; ++e) {
        const bool fresh = visited.stamp[nb[e]] != visited.generation;
        const float d = distanceTo(nb[e]);
        if (fresh) offer(nb[e], d);
      }
    }
    if (pool.front().d < out.squared_distance) {
      out.squared_distance = pool.front().d;
      out.word = pool.front().word;
    }
  }
  return out;
}

}  // namespace strata
