// The approximate-nearest-neighbour libraries bench/quantize measures GNNS against, in the same run: FLANN's
// hierarchical k-means tree and randomized kd-trees (Debian libflann-dev) and hnswlib's HNSW (libhnswlib-dev).
// Each answers one query at a time, like the quantizers, and runs as its users run it: its own distance kernel,
// nothing counted inside quantize() (distance_computations is 0 there). Its work is counted apart, by distances().
#pragma once

#include <memory>
#include <string>

#include "strata/place/quantizer.h"

namespace strata::bench {

class AnnPeer : public Quantizer {
 public:
  // The distances one query costs, counted in a separate pass (never inside a timed loop): for HNSW exactly (its
  // distance function wrapped in a counter for the call), for FLANN its "checks" (leaves visited, a lower bound).
  virtual int distances(const float* descriptor) const = 0;
};

std::unique_ptr<AnnPeer> flannKMeansTree(const Descriptors& words, int checks, int branching = 32);
std::unique_ptr<AnnPeer> flannKdTrees(const Descriptors& words, int checks, int trees = 4);

// hnswlib's HNSW with its own L2 kernel (with the build's flags: SSE for baseline x86-64) or, with
// strata_kernel, Strata's run-time-dispatched one (distance_kernel.h), to compare the searches on equal kernels.
class HnswIndex {
 public:
  HnswIndex(const Descriptors& words, int M, int ef_construction = 200, bool strata_kernel = false);
  ~HnswIndex();
  // A quantizer searching this index with `ef` (the index's own setting: the newest peer of an index sets it); the
  // index must outlive it.
  std::unique_ptr<AnnPeer> search(int ef) const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace strata::bench
