#include "strata/place/knn_graph.h"

#include <algorithm>
#include <string>
#include <thread>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {

KnnGraph buildKnnGraphExact(const Descriptors& points, int k, int threads) {
  const int n = static_cast<int>(points.rows()), dim = static_cast<int>(points.cols());
  if (k <= 0 || k >= n)
    throw InvalidArgument("k-NN graph: k must be in 1.." + std::to_string(n - 1) + ", got " + std::to_string(k));
  KnnGraph g;
  g.k = k;
  g.neighbours.assign(static_cast<std::size_t>(n) * k, -1);
  g.offsets.resize(n + 1);
  for (int i = 0; i <= n; ++i) g.offsets[i] = i * k;
  const unsigned hw = std::thread::hardware_concurrency();
  const int workers = threads > 0 ? threads : static_cast<int>(std::max(1u, hw));
  auto work = [&](int worker) {
    std::vector<std::pair<float, int>> scored(n - 1);
    for (int i = worker; i < n; i += workers) {
      int m = 0;
      for (int j = 0; j < n; ++j) {
        if (j != i) scored[m++] = {squaredDistance(points.row(i).data(), points.row(j).data(), dim), j};
      }
      std::partial_sort(scored.begin(), scored.begin() + k, scored.end());
      for (int e = 0; e < k; ++e) g.neighbours[static_cast<std::size_t>(i) * k + e] = scored[e].second;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  return g;
}

namespace {

// A node's k nearest so far, sorted by distance, each flagged new until it has been introduced to the others.
struct NeighbourList {
  std::vector<std::pair<float, int>> items;
  std::vector<bool> fresh;

  // Inserts j at distance d if it is nearer than the farthest and not present; returns whether it was inserted.
  bool offer(int j, float d, int k) {
    if (static_cast<int>(items.size()) == k && d >= items.back().first) return false;
    for (const auto& [dd, jj] : items) {
      if (jj == j) return false;
    }
    const auto at = std::upper_bound(items.begin(), items.end(), std::make_pair(d, j));
    fresh.insert(fresh.begin() + (at - items.begin()), true);
    items.insert(at, {d, j});
    if (static_cast<int>(items.size()) > k) {
      items.pop_back();
      fresh.pop_back();
    }
    return true;
  }
};

}  // namespace

KnnGraph buildKnnGraphApproximate(const Descriptors& points, int k, std::uint64_t seed, int rounds, double delta) {
  const int n = static_cast<int>(points.rows()), dim = static_cast<int>(points.cols());
  if (k <= 0 || k >= n)
    throw InvalidArgument("k-NN graph: k must be in 1.." + std::to_string(n - 1) + ", got " + std::to_string(k));
  auto distance = [&](int a, int b) { return squaredDistance(points.row(a).data(), points.row(b).data(), dim); };
  std::vector<NeighbourList> lists(n);
  std::uint64_t state = seed;  // successive SplitMix64 words
  auto next = [&] {
    const std::uint64_t word = splitMix64(state);
    state += 0x9e3779b97f4a7c15ULL;
    return word;
  };
  for (int i = 0; i < n; ++i) {
    while (static_cast<int>(lists[i].items.size()) < k) {
      const int j = static_cast<int>(next() % n);
      if (j != i) lists[i].offer(j, distance(i, j), k);
    }
  }
  for (int round = 0; round < rounds; ++round) {
    // Each node's new and old neighbours, forward and reverse.
    std::vector<std::vector<int>> fresh(n), old(n);
    for (int i = 0; i < n; ++i) {
      for (std::size_t e = 0; e < lists[i].items.size(); ++e) {
        const int j = lists[i].items[e].second;
        (lists[i].fresh[e] ? fresh : old)[i].push_back(j);
        (lists[i].fresh[e] ? fresh : old)[j].push_back(i);
        lists[i].fresh[e] = false;
      }
    }
    std::size_t updates = 0;
    for (int i = 0; i < n; ++i) {
      const auto& f = fresh[i];
      for (std::size_t a = 0; a < f.size(); ++a) {
        for (std::size_t b = a + 1; b < f.size(); ++b) {
          if (f[a] == f[b]) continue;
          const float d = distance(f[a], f[b]);
          updates += lists[f[a]].offer(f[b], d, k) + lists[f[b]].offer(f[a], d, k);
        }
        for (int o : old[i]) {
          if (o == f[a]) continue;
          const float d = distance(f[a], o);
          updates += lists[f[a]].offer(o, d, k) + lists[o].offer(f[a], d, k);
        }
      }
    }
    if (updates < delta * n * k) break;
  }
  KnnGraph g;
  g.k = k;
  g.offsets.assign(1, 0);
  for (const NeighbourList& l : lists) {
    for (const auto& [d, j] : l.items) g.neighbours.push_back(j);
    g.offsets.push_back(static_cast<int>(g.neighbours.size()));
  }
  return g;
}

KnnGraph withReverseEdges(const Descriptors& points, const KnnGraph& graph, int max_degree) {
  const int n = graph.nodes(), dim = static_cast<int>(points.cols());
  if (n != points.rows()) throw InvalidArgument("withReverseEdges: the graph is not over these points");
  if (max_degree < 1) throw InvalidArgument("withReverseEdges: max_degree must be positive");
  std::vector<std::vector<int>> lists(n);
  for (int i = 0; i < n; ++i) {
    for (int e = 0; e < graph.degree(i); ++e) {
      const int j = graph.of(i)[e];
      lists[i].push_back(j);
      lists[j].push_back(i);
    }
  }
  KnnGraph out;
  out.k = graph.k;
  out.offsets.assign(1, 0);
  for (int i = 0; i < n; ++i) {
    std::vector<int>& l = lists[i];
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
    std::vector<std::pair<float, int>> scored;
    for (int j : l) scored.emplace_back(squaredDistance(points.row(i).data(), points.row(j).data(), dim), j);
    std::sort(scored.begin(), scored.end());
    if (static_cast<int>(scored.size()) > max_degree) scored.resize(max_degree);
    for (const auto& [d, j] : scored) out.neighbours.push_back(j);
    out.offsets.push_back(static_cast<int>(out.neighbours.size()));
  }
  return out;
}

KnnGraph diversified(const Descriptors& points, const KnnGraph& graph, int max_degree) {
  const int n = graph.nodes(), dim = static_cast<int>(points.cols());
  if (n != points.rows()) throw InvalidArgument("diversified: the graph is not over these points");
  if (max_degree < 1) throw InvalidArgument("diversified: max_degree must be positive");
  KnnGraph out;
  out.k = graph.k;
  out.offsets.assign(1, 0);
  std::vector<int> kept;
  for (int i = 0; i < n; ++i) {
    kept.clear();
    const float* pi = points.row(i).data();
    for (int e = 0; e < graph.degree(i) && static_cast<int>(kept.size()) < max_degree; ++e) {
      const int c = graph.of(i)[e];  // nearest first
      const float* pc = points.row(c).data();
      const float to_node = squaredDistance(pc, pi, dim);
      bool diverse = true;
      for (int k : kept) {
        if (squaredDistance(pc, points.row(k).data(), dim) < to_node) {
          diverse = false;
          break;
        }
      }
      if (diverse) kept.push_back(c);
    }
    out.neighbours.insert(out.neighbours.end(), kept.begin(), kept.end());
    out.offsets.push_back(static_cast<int>(out.neighbours.size()));
  }
  return out;
}

}  // namespace strata
