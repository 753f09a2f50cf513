// The approximate-nearest-neighbour libraries bench/quantize measures GNNS against, in the same run: FLANN's
// hierarchical k-means tree and randomized kd-trees (Debian libflann-dev) and hnswlib's HNSW (libhnswlib-dev).
// Each answers one query at a time, like the quantizers, and reports what it counts as work per query.
#pragma once

#include <memory>
#include <string>

#include "strata/place/quantizer.h"

namespace strata::bench {

// A peer behind the Quantizer interface; distance_computations is FLANN's "checks" (leaves visited, a lower bound of
// the distances it computes) and, for HNSW, the distances its space computed (counted exactly).
std::unique_ptr<Quantizer> flannKMeansTree(const Descriptors& words, int checks, int branching = 32);
std::unique_ptr<Quantizer> flannKdTrees(const Descriptors& words, int checks, int trees = 4);
std::unique_ptr<Quantizer> hnsw(const Descriptors& words, int ef, int M = 16, int ef_construction = 200);

}  // namespace strata::bench
