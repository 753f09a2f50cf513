#include "strata/place/knn_graph.h"

#include <algorithm>
#include <string>
#include <thread>

#include "strata/core/errors.h"

namespace strata {

KnnGraph buildKnnGraphExact(const Descriptors& points, int k, int threads) {
  const int n = static_cast<int>(points.rows()), dim = static_cast<int>(points.cols());
  if (k <= 0 || k >= n) throw InvalidArgument("k-NN graph: k must be in 1.." + std::to_string(n - 1) + ", got " + std::to_string(k));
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
