// Quantizers: the word of a vocabulary nearest to a descriptor, each counting its distance computations.
//
//   LinearScanQuantizer: every word (the exact reference).
//   GnnsQuantizer: greedy search on the words' k-NN graph (GNNS, Hajebi et al., IJCAI 2011): from a start word,
//     move to the nearest of its first E graph neighbours while that is nearer to the query, for at most T steps;
//     R restarts from random words; the nearest word seen wins. With a hint (SGNNS, Hajebi & Zhang 2013: the word
//     of the feature matched in the previous frame), the first descent starts there and `seeded_restarts` replace R.
//     A feature the ratio test leaves unmatched still has a nearest feature in the previous frame, usually a
//     near view of the same or a similar patch: its word is a weaker start, searched with a larger pool.
// Random starts are drawn from the hint's seed, so the same query and seed give the same answer.
// GNNS keeps its own copy of the words and their graph, each word's vector beside its neighbour list (see below),
// and computes distances with the CPU's widest kernel (distance_kernel.h; the same bits as squaredDistance).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "strata/core/cache_aligned.h"
#include "strata/place/descriptors.h"
#include "strata/place/distance_kernel.h"
#include "strata/place/knn_graph.h"

namespace strata {

struct QuantizeHint {
  int start_word = -1;     // SGNNS: where to start (-1: none)
  std::uint64_t seed = 0;  // for the random restarts
  bool weak = false;       // the start is the word of the nearest previous feature, not of a ratio-test match
};

struct Quantized {
  int word = -1;
  float squared_distance = 0;
  int distance_computations = 0;
};

class Quantizer {
 public:
  virtual ~Quantizer() = default;
  // `descriptor` has the words' dimension.
  virtual Quantized quantize(const float* descriptor, const QuantizeHint& hint = {}) const = 0;
};

class LinearScanQuantizer final : public Quantizer {
 public:
  explicit LinearScanQuantizer(const Descriptors& words) : words_(words) {}
  Quantized quantize(const float* descriptor, const QuantizeHint& hint = {}) const override;

 private:
  const Descriptors& words_;
};

struct GnnsOptions {
  int restarts = 4;         // R
  int steps = 30;           // T: greedy steps per restart (a descent also stops at a local minimum)
  int expansions = 10;      // E: graph neighbours examined per step (at most a node's degree)
  int seeded_restarts = 1;  // R when a start word is given (SGNNS)
  // K: the descent keeps the `pool` nearest words seen and steps from the nearest one not yet expanded, stopping
  // when all of them are; 1 is plain GNNS (step to the nearest neighbour while it improves).
  int pool = 1;
  int seeded_pool = 0;     // K for a descent from a start word (0: pool); a good start needs a smaller pool
  int weak_seed_pool = 0;  // K for a descent from a weak start (0: pool)
  // P > 0: a descent without a start word starts from the nearest of P entry words spread evenly over the
  // vocabulary (P distances, computed first) instead of a random word, as HNSW's upper layers give its bottom
  // layer a start near the query; a descent from a weak start word starts from both. Restarts after the first stay
  // random; a start word that is not weak is used alone.
  int entry_words = 0;
};

class GnnsQuantizer final : public Quantizer {
 public:
  // Throws InvalidArgument when the graph is not over these words or an option is not positive. Neither argument
  // is kept: the quantizer copies what it needs.
  GnnsQuantizer(const Descriptors& words, const KnnGraph& graph, GnnsOptions options = {});
  Quantized quantize(const float* descriptor, const QuantizeHint& hint = {}) const override;
  const GnnsOptions& options() const { return options_; }

 private:
  // A step reads one word's neighbour list and then its neighbours' vectors. Word w's record, at w * stride_ bytes,
  // holds its vector, then its first E neighbours (their count first), padded to whole cache lines: the list
  // arrives with the vector whose distance was computed before, and the next vectors are prefetched while the
  // current one's distance is computed.
  const float* vectorOf(int word) const {
    return reinterpret_cast<const float*>(records_.data() + static_cast<std::size_t>(word) * stride_);
  }
  const std::int32_t* linksOf(int word) const {
    return reinterpret_cast<const std::int32_t*>(records_.data() + static_cast<std::size_t>(word) * stride_ +
                                                 links_offset_);
  }

  // The nearest entry word, its distance left in known[]; every entry word is marked seen and counted.
  int nearestEntry(const float* descriptor, std::uint16_t* stamp, float* known, std::uint16_t generation,
                   Quantized& out) const;

  std::vector<std::byte, CacheAlignedAllocator<std::byte>> records_;
  std::vector<int> entry_words_;  // spread evenly over the words
  std::size_t stride_ = 0, links_offset_ = 0;
  int words_ = 0, dimension_ = 0;
  SquaredDistanceKernel distance_;
  GnnsOptions options_;
};

}  // namespace strata
