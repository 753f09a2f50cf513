#include "strata/place/quantizer.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "strata/core/errors.h"
#include "strata/core/random.h"

namespace strata {
namespace {

// Distances already computed for the current query (so revisits cost nothing), per thread. 16-bit stamps (cleared
// every 65,535 queries) keep a 10,000-word vocabulary's in the L1 cache, where a step tests a word's every neighbour.
struct Visited {
  std::vector<std::uint16_t> stamp;
  std::vector<float> distance;
  std::uint16_t generation = 0;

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
  const SquaredDistanceKernel distance = fastestSquaredDistance();
  for (Eigen::Index w = 0; w < words_.rows(); ++w) {
    const float d = distance(descriptor, words_.row(w).data(), dim);
    if (d < out.squared_distance) {
      out.squared_distance = d;
      out.word = static_cast<int>(w);
    }
  }
  out.distance_computations = static_cast<int>(words_.rows());
  return out;
}

GnnsQuantizer::GnnsQuantizer(const Descriptors& words, const KnnGraph& graph, GnnsOptions options)
    : distance_(fastestSquaredDistance()), options_(options) {
  if (words.rows() == 0) throw InvalidArgument("GNNS: the vocabulary has no words");
  if (graph.nodes() != words.rows()) {
    throw InvalidArgument("GNNS: the graph has " + std::to_string(graph.nodes()) + " nodes for " +
                          std::to_string(words.rows()) + " words");
  }
  if (options.restarts < 1 || options.steps < 1 || options.expansions < 1 || options.seeded_restarts < 1 ||
      options.pool < 1 || options.seeded_pool < 0 || options.weak_seed_pool < 0 || options.entry_words < 0) {
    throw InvalidArgument("GNNS: restarts, steps, expansions, seeded restarts and pool must be positive");
  }
  words_ = static_cast<int>(words.rows());
  dimension_ = static_cast<int>(words.cols());
  int links = 0;
  for (int w = 0; w < words_; ++w) links = std::max(links, std::min(options.expansions, graph.degree(w)));
  links_offset_ = sizeof(float) * static_cast<std::size_t>(dimension_);
  const std::size_t bytes = links_offset_ + sizeof(std::int32_t) * (1 + static_cast<std::size_t>(links));
  stride_ = (bytes + kCacheLine - 1) / kCacheLine * kCacheLine;
  records_.assign(stride_ * static_cast<std::size_t>(words_), std::byte{0});
  for (int w = 0; w < words_; ++w) {
    std::byte* record = records_.data() + static_cast<std::size_t>(w) * stride_;
    std::memcpy(record, words.row(w).data(), links_offset_);
    const std::int32_t degree = std::min(options.expansions, graph.degree(w));
    std::memcpy(record + links_offset_, &degree, sizeof degree);
    std::memcpy(record + links_offset_ + sizeof degree, graph.of(w), sizeof(std::int32_t) * degree);
  }
  const int entries = std::min(options.entry_words, words_);
  for (int i = 0; i < entries; ++i)
    entry_words_.push_back(static_cast<int>(static_cast<long>(i) * words_ / entries));
}

namespace {

// The nearest words seen in one descent, sorted by distance, with whether each was expanded; as three arrays, so
// that finding an insertion point is a count the compiler vectorizes (no unpredictable branches of a binary
// search), and with a cursor below which every word is expanded.
class Pool {
 public:
  void reset(std::size_t capacity) {
    capacity_ = capacity;
    size_ = cursor_ = 0;
    if (distance_.size() < capacity + 1) {
      distance_.resize(capacity + 1);
      word_.resize(capacity + 1);
      expanded_.resize(capacity + 1);
    }
  }
  // Keeps w if it is among the `capacity` nearest; a tie goes after the words already kept.
  void offer(int w, float d) {
    if (size_ == capacity_ && d >= distance_[size_ - 1]) return;
    std::size_t at = 0;
    for (std::size_t i = 0; i < size_; ++i) at += distance_[i] <= d;
    const std::size_t last = size_ == capacity_ ? size_ - 1 : size_;  // the first one that moves out, or the end
    for (std::size_t i = last; i > at; --i) {
      distance_[i] = distance_[i - 1];
      word_[i] = word_[i - 1];
      expanded_[i] = expanded_[i - 1];
    }
    distance_[at] = d;
    word_[at] = w;
    expanded_[at] = 0;
    size_ = std::min(size_ + 1, capacity_);
    cursor_ = std::min(cursor_, at);
  }
  // The nearest word not expanded yet, now marked expanded; -1 when every word is.
  int expandNext() {
    while (cursor_ < size_ && expanded_[cursor_]) ++cursor_;
    if (cursor_ == size_) return -1;
    expanded_[cursor_] = 1;
    return word_[cursor_];
  }
  int nearestWord() const { return word_[0]; }
  float nearestDistance() const { return distance_[0]; }

 private:
  std::vector<float> distance_;
  std::vector<int> word_;
  std::vector<std::uint8_t> expanded_;
  std::size_t capacity_ = 0, size_ = 0, cursor_ = 0;
};

}  // namespace

int GnnsQuantizer::nearestEntry(const float* descriptor, std::uint16_t* stamp, float* known,
                                std::uint16_t generation, Quantized& out) const {
  int best = entry_words_.front();
  float best_d = std::numeric_limits<float>::infinity();
  for (const int w : entry_words_) {
    // Marked seen, so that the descent does not compute them again; only the nearest enters the pool.
    stamp[w] = generation;
    const float d = distance_(descriptor, vectorOf(w), dimension_);
    ++out.distance_computations;
    if (d < best_d) {
      best_d = d;
      best = w;
    }
  }
  known[best] = best_d;
  return best;
}

Quantized GnnsQuantizer::quantize(const float* descriptor, const QuantizeHint& hint) const {
  thread_local Visited visited_of_thread;
  thread_local Pool pool_of_thread;
  thread_local std::vector<int> fresh_of_thread;
  Visited& visited = visited_of_thread;
  Pool& pool = pool_of_thread;
  std::vector<int>& fresh = fresh_of_thread;
  const std::size_t n = static_cast<std::size_t>(words_);
  visited.start(n);
  std::uint16_t* const stamp = visited.stamp.data();
  float* const known = visited.distance.data();
  const std::uint16_t generation = visited.generation;
  const bool seeded = hint.start_word >= 0 && static_cast<std::size_t>(hint.start_word) < n;
  const int restarts = seeded ? options_.seeded_restarts : options_.restarts;
  // Only a later restart can start from a word already seen and need its distance again.
  const bool remember = restarts > 1;
  Quantized out;
  out.squared_distance = std::numeric_limits<float>::infinity();
  auto distanceTo = [&](int w) {
    ++out.distance_computations;
    const float d = distance_(descriptor, vectorOf(w), dimension_);
    if (remember) known[w] = d;
    return d;
  };
  const int seeded_pool = hint.weak ? options_.weak_seed_pool : options_.seeded_pool;
  const std::size_t pool_size = static_cast<std::size_t>(seeded && seeded_pool > 0 ? seeded_pool : options_.pool);
  for (int r = 0; r < restarts; ++r) {
    const int start = seeded && r == 0 ? hint.start_word : static_cast<int>(splitMix64(hint.seed * 1000003ULL + r) % n);
    pool.reset(pool_size);
    // Entry words replace a first random start and stand beside a weak one (the descent goes on from the nearer).
    const bool entry = r == 0 && !entry_words_.empty() && (!seeded || hint.weak);
    const int entry_start = entry ? nearestEntry(descriptor, stamp, known, generation, out) : -1;
    if (entry_start >= 0) pool.offer(entry_start, known[entry_start]);
    if (entry_start < 0 || (seeded && start != entry_start)) {
      if (stamp[start] != generation) {  // a revisited start costs nothing: its distance is known
        stamp[start] = generation;
        known[start] = distanceTo(start);
      }
      pool.offer(start, known[start]);
    }
    for (int t = 0; t < options_.steps; ++t) {
      const int next = pool.expandNext();
      if (next < 0) break;  // every word of the pool expanded: a local minimum
      const std::int32_t* links = linksOf(next);
      // The neighbours not seen yet, in list order, gathered without a branch (most have been seen, but which is
      // not predictable); their vectors are fetched before the first distance.
      const std::int32_t degree = links[0];
      fresh.resize(static_cast<std::size_t>(degree));
      std::size_t fresh_count = 0;
      for (std::int32_t e = 1; e <= degree; ++e) {
        const int w = links[e];
        const bool unseen = stamp[w] != generation;
        stamp[w] = generation;
        fresh[fresh_count] = w;
        fresh_count += unseen;
      }
      fresh.resize(fresh_count);
      for (const int w : fresh) {
        const char* record = reinterpret_cast<const char*>(vectorOf(w));
        for (std::size_t line = 0; line < stride_; line += kCacheLine) __builtin_prefetch(record + line);
      }
      for (const int w : fresh) pool.offer(w, distanceTo(w));
    }
    if (pool.nearestDistance() < out.squared_distance) {
      out.squared_distance = pool.nearestDistance();
      out.word = pool.nearestWord();
    }
  }
  return out;
}

}  // namespace strata
