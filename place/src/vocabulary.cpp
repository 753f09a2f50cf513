#include "strata/place/vocabulary.h"

#include <algorithm>
#include <limits>
#include <string>
#include <thread>

#include "strata/core/errors.h"
#include "strata/core/random.h"
#include "strata/place/batched_search.h"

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
      for (int i = begin; i < end; ++i) nearest[i] = std::min(nearest[i], squaredDistance(x.row(i).data(), centres.row(c).data(), dim));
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

}  // namespace

Vocabulary trainVocabulary(const Descriptors& x, const KMeansOptions& o) {
  const int n = static_cast<int>(x.rows()), dim = static_cast<int>(x.cols()), k = o.words;
  if (k < 2 || n < k) {
    throw InvalidArgument("k-means: " + std::to_string(k) + " words need at least as many descriptors, got " + std::to_string(n));
  }
  const bool binary = o.kind == DescriptorKind::Binary;
  if (binary && !isBitVectorSet(x)) throw InvalidArgument("k-majority: the training descriptors are not bit vectors (0/1 values)");
  const int workers = workerCount(o.threads);
  Rng rng(o.seed);
  Vocabulary v;
  v.words = seedCentres(x, k, rng, workers);
  std::vector<int> assignment(n, -1);
  std::vector<float> distance(n, 0);
  for (int it = 0; it < o.iterations; ++it) {
    const BatchedNearest nearest = nearestWordsBatched(x, v.words, workers);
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
  const int graph_k = std::min(o.graph_k, k - 1);
  const KnnGraph knn = k <= o.exact_graph_up_to ? buildKnnGraphExact(v.words, graph_k, o.threads)
                                                : buildKnnGraphApproximate(v.words, graph_k, o.seed);
  v.graph = diversified(v.words, withReverseEdges(v.words, knn, 2 * graph_k), 2 * graph_k);
  return v;
}

}  // namespace strata
