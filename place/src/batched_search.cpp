#include "strata/place/batched_search.h"

#include <algorithm>
#include <limits>
#include <thread>

#include "strata/core/errors.h"

namespace strata {

BatchedNearest nearestWordsBatched(const Descriptors& queries, const Descriptors& words, int threads) {
  if (queries.cols() != words.cols()) throw InvalidArgument("batched search: queries and words differ in dimension");
  const Eigen::Index n = queries.rows(), c = words.rows();
  BatchedNearest out;
  out.word.assign(n, -1);
  out.squared_distance.assign(n, std::numeric_limits<float>::infinity());
  const Eigen::VectorXf word_norms = words.rowwise().squaredNorm();
  const unsigned hw = std::thread::hardware_concurrency();
  const int workers = threads > 0 ? threads : static_cast<int>(std::max(1u, hw));
  constexpr Eigen::Index kBlock = 1024;
  auto work = [&](int worker) {
    Eigen::MatrixXf dots;
    for (Eigen::Index begin = worker * kBlock; begin < n; begin += workers * kBlock) {
      const Eigen::Index rows = std::min(kBlock, n - begin);
      dots.noalias() = queries.middleRows(begin, rows) * words.transpose();
      for (Eigen::Index i = 0; i < rows; ++i) {
        const float qn = queries.row(begin + i).squaredNorm();
        Eigen::Index best = 0;
        float best_d = std::numeric_limits<float>::infinity();
        for (Eigen::Index w = 0; w < c; ++w) {
          const float d = qn + word_norms[w] - 2 * dots(i, w);
          if (d < best_d) {
            best_d = d;
            best = w;
          }
        }
        out.word[begin + i] = static_cast<int>(best);
        out.squared_distance[begin + i] = std::max(0.0f, best_d);
      }
    }
  };
  Eigen::setNbThreads(1);  // the workers split the queries; each GEMM runs on one thread
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  return out;
}

RatioMatches ratioMatches(const Descriptors& queries, const Descriptors& train, float ratio, DescriptorKind kind) {
  if (queries.cols() != train.cols()) throw InvalidArgument("matchByRatio: the two sets differ in dimension");
  RatioMatches out{std::vector<int>(queries.rows(), -1), std::vector<int>(queries.rows(), -1)};
  if (train.rows() == 0) return out;
  // d below is the squared Euclidean distance: the Hamming distance itself for bit vectors.
  const float squared_ratio = kind == DescriptorKind::Binary ? ratio : ratio * ratio;
  const Eigen::VectorXf train_norms = train.rowwise().squaredNorm();
  const Eigen::MatrixXf dots = queries * train.transpose();
  for (Eigen::Index i = 0; i < queries.rows(); ++i) {
    const float qn = queries.row(i).squaredNorm();
    float first = std::numeric_limits<float>::infinity(), second = first;
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < train.rows(); ++j) {
      const float d = std::max(0.0f, qn + train_norms[j] - 2 * dots(i, j));
      if (d < first) {
        second = first;
        first = d;
        best = j;
      } else if (d < second) {
        second = d;
      }
    }
    out.nearest[i] = static_cast<int>(best);
    // One train row has no second nearest to compare with: no match.
    if (train.rows() >= 2 && first < squared_ratio * second) out.match[i] = static_cast<int>(best);
  }
  return out;
}

std::vector<int> matchByRatio(const Descriptors& queries, const Descriptors& train, float ratio, DescriptorKind kind) {
  return ratioMatches(queries, train, ratio, kind).match;
}

std::vector<std::pair<int, int>> mutualMatches(const Descriptors& a, const Descriptors& b, float ratio,
                                               DescriptorKind kind) {
  const std::vector<int> ab = matchByRatio(a, b, ratio, kind), ba = matchByRatio(b, a, ratio, kind);
  std::vector<std::pair<int, int>> out;
  for (std::size_t i = 0; i < ab.size(); ++i) {
    if (ab[i] >= 0 && ba[ab[i]] == static_cast<int>(i)) out.emplace_back(static_cast<int>(i), ab[i]);
  }
  return out;
}

}  // namespace strata
