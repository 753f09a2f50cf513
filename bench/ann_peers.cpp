#include "ann_peers.h"

#include <atomic>

#include <hnswlib/hnswlib.h>
#include <flann/flann.hpp>

namespace strata::bench {
namespace {

class FlannPeer final : public Quantizer {
 public:
  FlannPeer(const Descriptors& words, const flann::IndexParams& params, int checks)
      : data_(const_cast<float*>(words.data()), words.rows(), words.cols()), index_(data_, params), checks_(checks) {
    index_.buildIndex();
  }
  Quantized quantize(const float* descriptor, const QuantizeHint&) const override {
    flann::Matrix<float> query(const_cast<float*>(descriptor), 1, data_.cols);
    std::vector<std::vector<size_t>> indices;
    std::vector<std::vector<float>> distances;
    flann::SearchParams params(checks_);
    params.cores = 1;
    const_cast<flann::Index<flann::L2<float>>&>(index_).knnSearch(query, indices, distances, 1, params);
    Quantized out;
    out.word = indices[0].empty() ? -1 : static_cast<int>(indices[0][0]);
    out.squared_distance = distances[0].empty() ? 0 : distances[0][0];
    out.distance_computations = checks_;
    return out;
  }

 private:
  flann::Matrix<float> data_;
  flann::Index<flann::L2<float>> index_;
  int checks_;
};

// hnswlib's L2 space with every distance counted.
std::atomic<long> hnsw_distances{0};

float countedL2(const void* a, const void* b, const void* dimension) {
  hnsw_distances.fetch_add(1, std::memory_order_relaxed);
  const float* x = static_cast<const float*>(a);
  const float* y = static_cast<const float*>(b);
  const std::size_t d = *static_cast<const std::size_t*>(dimension);
  float s = 0;
  for (std::size_t i = 0; i < d; ++i) {
    const float t = x[i] - y[i];
    s += t * t;
  }
  return s;
}

class CountedL2Space final : public hnswlib::SpaceInterface<float> {
 public:
  explicit CountedL2Space(std::size_t dimension) : dimension_(dimension) {}
  size_t get_data_size() override { return dimension_ * sizeof(float); }
  hnswlib::DISTFUNC<float> get_dist_func() override { return countedL2; }
  void* get_dist_func_param() override { return &dimension_; }

 private:
  std::size_t dimension_;
};

class HnswPeer final : public Quantizer {
 public:
  HnswPeer(const Descriptors& words, int ef, int M, int ef_construction)
      : space_(static_cast<std::size_t>(words.cols())),
        index_(&space_, static_cast<std::size_t>(words.rows()), M, ef_construction, 1) {
    for (Eigen::Index i = 0; i < words.rows(); ++i)
      index_.addPoint(words.row(i).data(), static_cast<hnswlib::labeltype>(i));
    index_.setEf(ef);
  }
  Quantized quantize(const float* descriptor, const QuantizeHint&) const override {
    const long before = hnsw_distances.load();
    auto result = const_cast<hnswlib::HierarchicalNSW<float>&>(index_).searchKnn(descriptor, 1);
    Quantized out;
    out.word = static_cast<int>(result.top().second);
    out.squared_distance = result.top().first;
    out.distance_computations = static_cast<int>(hnsw_distances.load() - before);
    return out;
  }

 private:
  CountedL2Space space_;
  hnswlib::HierarchicalNSW<float> index_;
};

}  // namespace

std::unique_ptr<Quantizer> flannKMeansTree(const Descriptors& words, int checks, int branching) {
  return std::make_unique<FlannPeer>(words, flann::KMeansIndexParams(branching, 11), checks);
}

std::unique_ptr<Quantizer> flannKdTrees(const Descriptors& words, int checks, int trees) {
  return std::make_unique<FlannPeer>(words, flann::KDTreeIndexParams(trees), checks);
}

std::unique_ptr<Quantizer> hnsw(const Descriptors& words, int ef, int M, int ef_construction) {
  return std::make_unique<HnswPeer>(words, ef, M, ef_construction);
}

}  // namespace strata::bench
