#include "strata/place/vocabulary.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/place/batched_search.h"
#include "strata/place/quantizer.h"

namespace strata {
namespace {

int workerCount(int threads) {
  const unsigned hw = std::thread::hardware_concurrency();
  return threads > 0 ? threads : static_cast<int>(std::max(1u, hw));
}

// Runs f(begin, end) over [0, n) split into contiguous chunks, one per worker.
template <class F>
void parallelFor(int n, int workers, F f) {
  std::vector<std::thread> pool;
  const int chunk = (n + workers - 1) / workers;
  for (int w = 1; w < workers; ++w) pool.emplace_back(f, std::min(n, w * chunk), std::min(n, (w + 1) * chunk));
  f(0, std::min(n, chunk));
  for (auto& t : pool) t.join();
}

// k-means++: each next centre drawn with probability proportional to the squared distance to the nearest centre.
Descriptors seedCentres(const Descriptors& x, int k, Rng& rng, int workers) {
  const int n = static_cast<int>(x.rows()), dim = static_cast<int>(x.cols());
  Descriptors centres(k, dim);
  std::vector<float> nearest(n, std::numeric_limits<float>::infinity());
  int chosen = static_cast<int>(rng.uniform(0, n)) % n;
  for (int c = 0; c < k; ++c) {
    centres.row(c) = x.row(chosen);
    parallelFor(n, workers, [&](int begin, int end) {
      for (int i = begin; i < end; ++i)
        nearest[i] = std::min(nearest[i], squaredDistance(x.row(i).data(), centres.row(c).data(), dim));
    });
    double total = 0;
    for (float d : nearest) total += d;
    double target = rng.uniform(0, 1) * total;
    chosen = n - 1;
    for (int i = 0; i < n; ++i) {
      target -= nearest[i];
      if (target <= 0) {
        chosen = i;
        break;
      }
    }
  }
  return centres;
}

// k-majority's centre: a bit is set when more than half of its cluster has it, cleared when fewer; a tie keeps it.
template <class Row>
void setMajorityBits(const Eigen::RowVectorXd& ones, int count, Row centre) {
  for (Eigen::Index j = 0; j < ones.size(); ++j) {
    const double twice = 2 * ones(j);
    if (twice != count) centre(j) = twice > count ? 1.0f : 0.0f;
  }
}

// Seeds per group: one each (a group is a region of the data), the rest in proportion to the groups' costs, as
// k-means++ would draw them, by largest remainder, never more than a group's size.
std::vector<int> seedShares(const std::vector<int>& sizes, const std::vector<double>& costs, int k) {
  const std::size_t groups = sizes.size();
  std::vector<int> share(groups, 0);
  int left = k;
  for (std::size_t g = 0; g < groups; ++g) {
    share[g] = sizes[g] > 0 ? 1 : 0;
    left -= share[g];
  }
  while (left > 0) {  // each pass hands out what it can; capped groups drop out
    double total = 0;
    for (std::size_t g = 0; g < groups; ++g) total += share[g] < sizes[g] ? costs[g] : 0.0;
    std::vector<std::pair<double, std::size_t>> remainders;
    int given = 0;
    for (std::size_t g = 0; g < groups; ++g) {
      if (share[g] >= sizes[g]) continue;
      const double exact = total > 0 ? left * costs[g] / total : static_cast<double>(left) / groups;
      const int whole = std::min(sizes[g] - share[g], static_cast<int>(exact));
      share[g] += whole;
      given += whole;
      remainders.emplace_back(exact - whole, g);
    }
    std::sort(remainders.begin(), remainders.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first > b.first : a.second < b.second;
    });
    for (const auto& [r, g] : remainders) {
      if (given >= left) break;
      if (share[g] < sizes[g]) {
        ++share[g];
        ++given;
      }
    }
    left -= given;
  }
  return share;
}

// Two-level k-means++ for large vocabularies: sqrt(k) centres by k-means++, the descriptors grouped by the nearest
// of them, each group's share of seeds (seedShares) drawn by k-means++ inside the group. About n sqrt(k) distances
// instead of the n k of k-means++ over all, and unlike a random sample it spreads seeds over separated regions.
Descriptors seedCentresInGroups(const Descriptors& x, int k, Rng& rng, int workers) {
  const int top = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(k))));
  const BatchedNearest group = nearestWordsBatched(x, seedCentres(x, top, rng, workers), workers);
  std::vector<std::vector<int>> members(top);
  std::vector<double> costs(top, 0.0);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    members[group.word[i]].push_back(static_cast<int>(i));
    costs[group.word[i]] += group.squared_distance[i];
  }
  std::vector<int> sizes(top);
  for (int g = 0; g < top; ++g) sizes[g] = static_cast<int>(members[g].size());
  const std::vector<int> share = seedShares(sizes, costs, k);
  Descriptors centres(k, x.cols());
  int next = 0;
  for (int g = 0; g < top; ++g) {
    if (share[g] == 0) continue;
    Descriptors part(sizes[g], x.cols());
    for (int i = 0; i < sizes[g]; ++i) part.row(i) = x.row(members[g][i]);
    centres.middleRows(next, share[g]) = seedCentres(part, share[g], rng, workers);
    next += share[g];
  }
  return centres;
}

KnnGraph wordGraph(const Descriptors& words, const KMeansOptions& o) {
  const int k = static_cast<int>(words.rows()), graph_k = std::min(o.graph_k, k - 1);
  const KnnGraph knn = k <= o.exact_graph_up_to ? buildKnnGraphExact(words, graph_k, o.threads)
                                                : buildKnnGraphApproximate(words, graph_k, o.seed);
  return diversified(words, withReverseEdges(words, knn, 2 * graph_k), 2 * graph_k);
}

// Each point's nearest centre by GNNS on the centres' graph, started from the point's previous centre (the first
// time from random words): centres move little between iterations, so a short descent finds the new nearest one,
// and the distance never exceeds that to the previous centre.
BatchedNearest nearestByGraph(const Descriptors& x, const Descriptors& centres, const std::vector<int>& previous,
                              const KMeansOptions& o, int workers) {
  GnnsOptions g;
  g.restarts = 2;
  g.steps = 1 << 20;
  g.expansions = 2 * o.graph_k;
  g.pool = o.assignment_pool;
  const KnnGraph graph = wordGraph(centres, o);
  const GnnsQuantizer search(centres, graph, g);
  const int n = static_cast<int>(x.rows());
  BatchedNearest out{std::vector<int>(n), std::vector<float>(n)};
  parallelFor(n, workers, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const Quantized q =
          search.quantize(x.row(i).data(), {previous[i], o.seed * 1000003ULL + static_cast<std::uint64_t>(i)});
      out.word[i] = q.word;
      out.squared_distance[i] = q.squared_distance;
    }
  });
  return out;
}

}  // namespace

Vocabulary trainVocabulary(const Descriptors& x, const KMeansOptions& o) {
  const int n = static_cast<int>(x.rows()), dim = static_cast<int>(x.cols()), k = o.words;
  if (k < 2 || n < k) {
    throw InvalidArgument("k-means: " + std::to_string(k) + " words need at least as many descriptors, got " +
                          std::to_string(n));
  }
  const bool binary = o.kind == DescriptorKind::Binary;
  if (binary && !isBitVectorSet(x))
    throw InvalidArgument("k-majority: the training descriptors are not bit vectors (0/1 values)");
  const int workers = workerCount(o.threads);
  const bool by_graph = k >= o.graph_assignment_from;
  Rng rng(o.seed);
  Vocabulary v;
  v.words = by_graph ? seedCentresInGroups(x, k, rng, workers) : seedCentres(x, k, rng, workers);
  std::vector<int> assignment(n, -1);
  std::vector<float> distance(n, 0);
  for (int it = 0; it < o.iterations; ++it) {
    const BatchedNearest nearest =
        by_graph ? nearestByGraph(x, v.words, assignment, o, workers) : nearestWordsBatched(x, v.words, workers);
    std::size_t changed = 0;
    for (int i = 0; i < n; ++i) {
      changed += assignment[i] != nearest.word[i];
      assignment[i] = nearest.word[i];
      distance[i] = nearest.squared_distance[i];
    }
    // Means in double, in index order: the same result for any thread count.
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k, dim);
    std::vector<int> counts(k, 0);
    for (int i = 0; i < n; ++i) {
      sums.row(assignment[i]) += x.row(i).cast<double>();
      ++counts[assignment[i]];
    }
    for (int c = 0; c < k; ++c) {
      if (counts[c] > 0) {
        if (binary) {
          setMajorityBits(sums.row(c), counts[c], v.words.row(c));
        } else {
          v.words.row(c) = (sums.row(c) / counts[c]).cast<float>();
        }
        continue;
      }
      // An empty cluster takes the point worst served by its centre.
      const int worst = static_cast<int>(std::max_element(distance.begin(), distance.end()) - distance.begin());
      v.words.row(c) = x.row(worst);
      distance[worst] = 0;
    }
    if (o.progress) o.progress(it + 1, o.iterations, changed);
    if (changed == 0) break;
  }
  v.kind = o.kind;
  v.idf.assign(k, 0.0f);
  v.graph = wordGraph(v.words, o);
  return v;
}

}  // namespace strata
