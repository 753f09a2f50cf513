// A visual vocabulary: words (k-means centres of training descriptors), their idf weights, and the k-NN graph over
// the words that GNNS searches. Saved and loaded in a versioned binary format (vocabulary_io.h).
#pragma once

#include <cstdint>
#include <functional>

#include "strata/place/binary_descriptors.h"
#include "strata/place/descriptors.h"
#include "strata/place/knn_graph.h"

namespace strata {

struct Vocabulary {
  Descriptors words;
  std::vector<float> idf;  // per word: log(N / n_w) over the training images (0 until computed)
  KnnGraph graph;
  DescriptorKind kind = DescriptorKind::Float;  // Binary: the words are bit vectors (binary_descriptors.h)
};

struct KMeansOptions {
  int words = 1000;
  // Binary: k-majority (Grana et al., 2013) over bit vectors: each centre bit is the majority of its cluster's bits
  // (a tie keeps the bit it had), so the words stay bit vectors and the distance stays Hamming.
  DescriptorKind kind = DescriptorKind::Float;
  int iterations = 10;  // Lloyd iterations after k-means++ seeding (stops early when no assignment changes)
  std::uint64_t seed = 1;
  int threads = 0;                // 0: all hardware threads
  int graph_k = 20;               // the words' k-NN graph (with reverse edges, diversified, degree <= 2 k)
  int exact_graph_up_to = 20000;  // words; larger vocabularies get their graph by NN-descent
  // From this many words on, approximate k-means (Philbin et al., CVPR 2007, there with kd-trees): two-level
  // k-means++ seeding (sqrt(k) groups, k-means++ inside each: n sqrt(k) distances instead of n k), and each
  // assignment by GNNS on the current words' graph, started from the descriptor's previous word with a pool of
  // `assignment_pool` (a few hundred distances instead of k).
  int graph_assignment_from = 20000;
  int assignment_pool = 64;
  // progress(iteration, iterations, changed assignments) after each Lloyd iteration
  std::function<void(int, int, std::size_t)> progress;
};

// k-means++ seeding (sampling by squared distance to the nearest centre, from a seeded generator: D^2 for floats,
// the Hamming distance itself for bits), then Lloyd iterations with exact assignment (batched matrix products,
// batched_search.h) on `threads` threads; from graph_assignment_from words on, approximate k-means as above. An
// emptied cluster is re-seeded with the point farthest from its centre.
// Deterministic for a seed and thread count. Throws InvalidArgument when there are fewer descriptors than words, or
// when binary training is given values other than 0 and 1.
Vocabulary trainVocabulary(const Descriptors& training, const KMeansOptions& options);

}  // namespace strata
