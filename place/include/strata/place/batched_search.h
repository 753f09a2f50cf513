// Exact nearest words for many descriptors at once, as matrix products: |q - w|^2 = |q|^2 + |w|^2 - 2 q . w, with
// the q . w of a block of queries against all words in one GEMM. The strongest simple exact baseline, and the
// assignment step of k-means.
#pragma once

#include <vector>

#include "strata/place/descriptors.h"

namespace strata {

struct BatchedNearest {
  std::vector<int> word;
  std::vector<float> squared_distance;
};

// On `threads` threads (0: all). Ties go to the lower word index.
BatchedNearest nearestWordsBatched(const Descriptors& queries, const Descriptors& words, int threads = 0);

}  // namespace strata
