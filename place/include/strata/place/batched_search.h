// Exact nearest words for many descriptors at once, as matrix products: |q - w|^2 = |q|^2 + |w|^2 - 2 q . w, with
// the q . w of a block of queries against all words in one GEMM. The strongest simple exact baseline, and the
// assignment step of k-means.
#pragma once

#include <utility>
#include <vector>

#include "strata/place/binary_descriptors.h"
#include "strata/place/descriptors.h"

namespace strata {

struct BatchedNearest {
  std::vector<int> word;
  std::vector<float> squared_distance;
};

// On `threads` threads (0: all). Ties go to the lower word index.
BatchedNearest nearestWordsBatched(const Descriptors& queries, const Descriptors& words, int threads = 0);

// Per query row, its nearest train row (-1 when train is empty) and, when that passes Lowe's ratio test (below),
// the same row as a match (else -1).
struct RatioMatches {
  std::vector<int> nearest;
  std::vector<int> match;
};
RatioMatches ratioMatches(const Descriptors& queries, const Descriptors& train, float ratio = 0.8f,
                          DescriptorKind kind = DescriptorKind::Float);

// Lowe's ratio test between two sets (a feature of one frame against those of another): for each query row, the
// index of its nearest train row when that is nearer than `ratio` times the second nearest, else -1. The ratio is
// of the descriptors' own distance: Euclidean for floats, Hamming for bit vectors (the squared Euclidean distance
// there), so the usual thresholds of both kinds apply.
std::vector<int> matchByRatio(const Descriptors& queries, const Descriptors& train, float ratio = 0.8f,
                              DescriptorKind kind = DescriptorKind::Float);

// Matches that pass the ratio test both ways and agree, as (row in a, row in b).
std::vector<std::pair<int, int>> mutualMatches(const Descriptors& a, const Descriptors& b, float ratio = 0.8f,
                                               DescriptorKind kind = DescriptorKind::Float);

}  // namespace strata
