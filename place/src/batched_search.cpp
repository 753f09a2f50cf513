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

}  // namespace strata
